"""``musclelab export-html``: the offline site (see :mod:`musclelab.site`).

Importing this module is cheap (the command line imports it to build its parser); the export
itself imports nbconvert, nbclient and the widget libraries when it runs.
"""

from __future__ import annotations

import sys

DESCRIPTION = (
    "Execute every notebook of --notebooks and write the offline site to --out: one page per "
    "notebook with its figures alive (their stored state; every tab of the app has its lab) "
    "and a static image of each figure for printing, index.html, model.html (--model) and "
    "api.html (the docstrings). Every script the pages load is in DIR/static: the site "
    "opens from disk with no network. The JavaScript comes from --node-modules (`make html` "
    "installs it with npm ci from web/package.json) and from the installed bqplot.")
EPILOG = ("Exit status: 0 success; 1 a notebook failed (the previous site is left as it was); "
          "2 invalid input or a missing file (one line 'musclelab: error: ...').")


def add_command(subparsers) -> None:
    """Add ``export-html`` to the ``musclelab`` command line's ``subparsers``."""
    from .build import DEFAULT_MODEL, DEFAULT_NODE_MODULES, DEFAULT_NOTEBOOKS, DEFAULT_OUT

    p = subparsers.add_parser(
        "export-html", help="write the offline HTML site (notebooks, model page, API)",
        description=DESCRIPTION, epilog=EPILOG, allow_abbrev=False)
    p.add_argument("--out", metavar="DIR", default=str(DEFAULT_OUT),
                   help=f"folder to write (default: {DEFAULT_OUT}); replaced if it holds an "
                        f"earlier export, refused if it holds anything else")
    p.add_argument("--notebooks", metavar="DIR", default=str(DEFAULT_NOTEBOOKS),
                   help=f"folder of the notebooks, every *.ipynb (default: {DEFAULT_NOTEBOOKS})")
    p.add_argument("--model", metavar="FILE", default=str(DEFAULT_MODEL),
                   help=f"markdown of the model page (default: {DEFAULT_MODEL})")
    p.add_argument("--node-modules", metavar="DIR", default=str(DEFAULT_NODE_MODULES),
                   help=f"npm packages of web/package.json (default: {DEFAULT_NODE_MODULES})")
    p.set_defaults(handler=run_export_html)


def run_export_html(args) -> int:
    from .build import export_site
    from .errors import ExportError, InputError

    def say(text: str) -> None:
        print(f"musclelab: {text}", flush=True)

    try:
        site = export_site(args.out, notebooks=args.notebooks, model=args.model,
                           node_modules=args.node_modules, log=say)
    except InputError as err:  # invalid input: the command line says it in one line
        raise ValueError(str(err)) from None
    except ExportError as err:
        print(f"musclelab: error: {err}", file=sys.stderr)
        return 1
    for page in site.pages:
        figures = f", {page.figures} figures" if page.figures else ""
        print(f"  {site.out / page.file}: {page.title}{figures}")
    for note, pages in site.notes.items():
        say(f"{note}: {pages} page{'s' if pages > 1 else ''}")
    print(f"Wrote {site.out}/ ({site.size_bytes / 1e6:.1f} MB, {len(site.pages)} pages) in "
          f"{site.seconds:.1f} s; open {site.out / 'index.html'} in a browser.")
    return 0
