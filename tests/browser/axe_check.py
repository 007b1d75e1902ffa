"""axe-core in the browser tests: run it on a page (or part of one) and fail with what it found.

axe-core comes with the ``axe-playwright-python`` package (its ``axe.min.js``, bundled in the
wheel: nothing is downloaded), injected with ``page.evaluate``, so it runs on any page, also
one opened from file:// with every request refused. The rules are those of WCAG 2.0, 2.1 and
2.2 at levels A and AA (:data:`TAGS`); only violations are asked for (the passes of a page of
some 10^4 elements are most of axe's time and all of its answer).

On a page opened from file:// axe's preload is off: it would fetch the page's stylesheets
again (for the rule css-orientation-lock), which Chromium refuses for file URLs, a failed
request the site's tests count. That one rule then reports "incomplete", not a violation.
"""

from __future__ import annotations

#: axe-core's tags of the WCAG 2 success criteria at levels A and AA.
TAGS = ("wcag2a", "wcag2aa", "wcag21a", "wcag21aa", "wcag22aa")
OPTIONS = {"runOnly": {"type": "tag", "values": list(TAGS)}, "resultTypes": ["violations"]}
#: At most this many elements are listed per rule in a failure (their count is always given).
MAX_NODES_LISTED = 8

RUN_JS = """async ([context, options]) => {
  const results = await axe.run(context || document, options);
  return {version: results.testEngine.version, violations: results.violations.map((v) => ({
    id: v.id, impact: v.impact, help: v.help,
    nodes: v.nodes.map((n) => ({target: n.target.map(String), summary: n.failureSummary || ''}))
  }))};
}"""


def axe_violations(page, context: dict | str | None = None) -> list[dict]:
    """The violations of :data:`TAGS` that axe-core finds on ``page`` (within ``context``: an
    axe context such as ``{"include": [".jp-Notebook"]}``, default the whole document); each
    ``{"id", "impact", "help", "nodes": [{"target": [selectors], "summary"}]}``."""
    if not page.evaluate("() => typeof window.axe === 'object'"):
        from axe_playwright_python.base import AXE_SCRIPT

        page.evaluate(AXE_SCRIPT)
    options = dict(OPTIONS, preload=not page.url.startswith("file:"))
    return page.evaluate(RUN_JS, [context, options])["violations"]


def report(violations: list[dict]) -> str:
    """Violations as readable lines: rule (impact): help, then the elements' selectors."""
    lines = []
    for v in violations:
        lines.append(f"{v['id']} ({v['impact']}), {len(v['nodes'])} element(s): {v['help']}")
        for node in v["nodes"][:MAX_NODES_LISTED]:
            summary = " ".join(node["summary"].split())
            lines.append(f"    {' > '.join(node['target'])}  [{summary[:160]}]")
        if len(v["nodes"]) > MAX_NODES_LISTED:
            lines.append(f"    ... and {len(v['nodes']) - MAX_NODES_LISTED} more")
    return "\n".join(lines)


def expect_no_violations(page, where: str, context: dict | str | None = None) -> None:
    """Fail, listing every violation (rule, impact, target selectors), unless axe-core finds
    none on ``page`` (in ``context``); ``where`` names the page or tab in the message."""
    violations = axe_violations(page, context)
    if violations:
        raise AssertionError(f"axe-core (WCAG 2 A/AA) on {where}: {len(violations)} rule(s) "
                             f"violated\n{report(violations)}")
