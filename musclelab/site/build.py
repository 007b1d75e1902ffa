"""The whole site: every notebook executed and written as a page, the model page, the API
reference, the index and ``static/``.

The site is built in a new folder beside ``out`` and put in its place at the end, so a failed
export leaves the previous site as it was. A folder that is not empty and was not written by
this exporter (it has no :data:`MARKER` file) is never replaced.
"""

from __future__ import annotations

import shutil
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

from .. import resources
from . import api_page, model_page, notebook_page
from .assets import STATIC, all_assets, copy_assets
from .errors import InputError
from .execute import JOBS, execute_all
from .pages import (
    ACCESS_JS,
    API_PAGE,
    INDEX,
    MODEL_PAGE,
    SITE_CSS,
    Link,
    access_js,
    index_page,
    site_css,
)

#: A file that says a folder is a site this exporter wrote (and may replace).
MARKER = ".musclelab-site"
DEFAULT_OUT = Path("site")
#: The notebooks and the model page installed with musclelab (:mod:`musclelab.resources`).
DEFAULT_NOTEBOOKS = resources.notebooks_dir()
DEFAULT_MODEL = resources.model_markdown()
DEFAULT_NODE_MODULES = Path("build/web/node_modules")


@dataclass(frozen=True)
class Page:
    """A page written: its file, title, the notebook it comes from and its live figures."""

    file: str
    title: str
    notebook: str | None = None
    figures: int = 0


@dataclass
class Site:
    """What an export wrote: the folder, its pages, notes (each with the number of pages it
    concerns), its size and how long it took."""

    out: Path
    pages: list[Page] = field(default_factory=list)
    notes: dict[str, int] = field(default_factory=dict)
    size_bytes: int = 0
    seconds: float = 0.0


def notebook_paths(folder: Path) -> list[Path]:
    """The notebooks of ``folder`` (``*.ipynb``), sorted by name: the numbered tutorials
    first, then the app."""
    folder = Path(folder)
    paths = sorted(p for p in folder.glob("*.ipynb") if p.is_file())
    if not paths:
        raise InputError(f"no notebooks (*.ipynb) in {folder}")
    return paths


def check_out(out: Path) -> None:
    """Refuse an ``out`` that exists and is not an empty folder or a site of ours."""
    out = Path(out)
    if not out.exists():
        return
    if not out.is_dir():
        raise InputError(f"--out {out} exists and is not a folder")
    if any(out.iterdir()) and not (out / MARKER).is_file():
        raise InputError(f"--out {out} is a folder with other content (no {MARKER} file): "
                          f"choose another folder or empty it")


def folder_size(path: Path) -> int:
    return sum(p.stat().st_size for p in Path(path).rglob("*") if p.is_file())


def export_site(out: Path = DEFAULT_OUT, *, notebooks: Path = DEFAULT_NOTEBOOKS,
                model: Path = DEFAULT_MODEL, node_modules: Path = DEFAULT_NODE_MODULES,
                jobs: int = JOBS, log=None) -> Site:
    """Write the site into ``out`` (see the module docstring); ``log`` (a function of one
    string) hears of each step. Raises :class:`~.errors.InputError` (or its
    :class:`~.errors.MissingAsset`) before anything is executed or written when an input is
    missing, and :class:`~.errors.ExportError` when a notebook fails."""
    start = time.monotonic()
    say = log or (lambda text: None)
    out, model = Path(out), Path(model)
    assets = all_assets(Path(node_modules))
    paths = notebook_paths(Path(notebooks))
    if not model.is_file():
        raise InputError(f"--model {model} does not exist (the model page's markdown)")
    check_out(out)

    say(f"executing {len(paths)} notebooks ({', '.join(p.name for p in paths)}), "
        f"{jobs} at a time")
    executed = execute_all(paths, jobs=jobs)

    out.parent.mkdir(parents=True, exist_ok=True)
    work = Path(tempfile.mkdtemp(prefix=f".{out.name}-", dir=out.parent))
    site = Site(out)
    try:
        static = work / STATIC
        copy_assets(assets, static)
        (static / SITE_CSS).write_text(site_css(), encoding="utf-8")
        (static / ACCESS_JS).write_text(access_js(), encoding="utf-8")
        links = []
        for path, nb in zip(paths, executed):
            href = f"{path.stem}.html"
            title = notebook_page.first_heading(nb, path.stem)
            body, info = notebook_page.render(nb, title, href)
            (work / href).write_text(body, encoding="utf-8")
            site.pages.append(Page(href, title, path.name, info["figures"]))
            for note in info["notes"]:
                site.notes[note] = site.notes.get(note, 0) + 1
            links.append(Link(href, title))
        body, title = model_page.render(model)
        (work / MODEL_PAGE).write_text(body, encoding="utf-8")
        site.pages.append(Page(MODEL_PAGE, title))
        (work / API_PAGE).write_text(api_page.render(), encoding="utf-8")
        site.pages.append(Page(API_PAGE, "API reference"))
        (work / INDEX).write_text(index_page(links), encoding="utf-8")
        site.pages.insert(0, Page(INDEX, "musclelab"))
        (work / MARKER).write_text("written by `musclelab export-html`; the folder is replaced "
                                   "by the next export\n", encoding="utf-8")
        if out.exists():
            shutil.rmtree(out)
        work.rename(out)
    except BaseException:
        shutil.rmtree(work, ignore_errors=True)
        raise
    site.size_bytes = folder_size(out)
    site.seconds = time.monotonic() - start
    return site
