"""The files that ship with musclelab: the notebooks and the model page.

They live in the repository's ``notebooks/`` (every ``*.ipynb``: the tutorials and the app that
``musclelab serve`` serves) and ``docs/`` (``model.md``, the site's model page, and ``api.md``),
where students, the Binder links and the README find them. pyproject.toml maps those two folders
onto the packages ``musclelab.notebooks`` and ``musclelab.docs`` (setuptools ``package-dir``), so
a wheel, and any regular ``pip install``, carries them inside the package. An editable install
(``pip install -e .``, what ``make`` does) or a checkout on ``sys.path`` has no such copy: there
they are the checkout's own folders, beside the package. This module is the one place that
knows; ``musclelab serve`` and ``musclelab export-html`` take their defaults from it.
"""

from __future__ import annotations

from importlib.resources import files
from pathlib import Path

__all__ = ["APP_NOTEBOOK", "api_markdown", "app_notebook", "docs_dir", "model_markdown",
           "notebooks_dir"]

#: The notebook of the whole app (Voila's entry point), in :func:`notebooks_dir`.
APP_NOTEBOOK = "app.ipynb"


def _shipped(folder: str) -> Path:
    """``folder`` inside the installed package, else the checkout's folder of that name."""
    package = Path(str(files(__package__)))
    inside = package / folder
    return inside if inside.is_dir() else package.parent / folder


def notebooks_dir() -> Path:
    """The folder of the notebooks (``*.ipynb``): the installed copy or the checkout's
    ``notebooks/``."""
    return _shipped("notebooks")


def app_notebook() -> Path:
    """The app's notebook, ``app.ipynb`` of :func:`notebooks_dir`."""
    return notebooks_dir() / APP_NOTEBOOK


def docs_dir() -> Path:
    """The folder of the model page and the API summary: the installed copy or the checkout's
    ``docs/``."""
    return _shipped("docs")


def model_markdown() -> Path:
    """``model.md``, the markdown of the site's model page."""
    return docs_dir() / "model.md"


def api_markdown() -> Path:
    """``api.md``, the API in short (``model.md`` links to it)."""
    return docs_dir() / "api.md"
