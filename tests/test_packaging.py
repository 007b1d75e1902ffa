"""The package as an instructor installs it: the notebooks and the model page come with it.

The quick tests check pyproject.toml's package list and where musclelab/resources.py finds the
shipped files. The ``wheel`` tests (slow; they run last, with the Binder tests) build the wheel
with ``python -m build`` (an sdist, then the wheel from it) from a copy of the files git would
commit, install it in a fresh venv outside the checkout, and from there run ``musclelab serve``
and ``musclelab export-html`` with their default notebooks and model page. The venv gets the
wheel alone; its dependencies are this test environment's (the paths of its packages, not its
``.pth`` files: the checkout's editable musclelab stays out, which a test checks), so that no
download stands between the test and what it tests (tests/test_binder.py installs from PyPI).
"""

from __future__ import annotations

import html as html_text
import json
import os
import subprocess
import sys
import sysconfig
import time
import urllib.error
import urllib.request
import zipfile
from pathlib import Path

import binder_env
import pytest
from browser_harness import ARTIFACTS, LOCALHOST, free_port, isolated_jupyter_env, running_server
from site_pages import NODE_MODULES

from musclelab import resources
from musclelab.cli import build_parser

REPO = Path(__file__).resolve().parents[1]
#: The repository's folders that the package carries, as pyproject.toml maps them.
SHIPPED = {"musclelab.notebooks": "notebooks", "musclelab.docs": "docs"}
NOTEBOOKS = sorted(p.name for p in (REPO / "notebooks").glob("*.ipynb"))
DOCS = sorted(p.name for p in (REPO / "docs").glob("*.md"))
#: `python -m build` (an isolated build env with setuptools from the index, the sdist, the
#: wheel) and the venv install of the app extras (~250 MB cold): minutes on a loaded runner.
BUILD_TIMEOUT_S = 600
PIP_TIMEOUT_S = binder_env.PIP_TIMEOUT_S
#: The class server's first kernel starts and runs the app before the page can have it (a few
#: seconds here, a cold start imports scipy and the widget libraries).
PAGE_TIMEOUT_S = 180
#: export-html executes every notebook, two at a time.
EXPORT_TIMEOUT_S = 900


# --- pyproject.toml and musclelab.resources (quick) -------------------------------------------


def test_every_package_folder_is_listed_and_the_shipped_folders_are_mapped():
    """setuptools ships only the packages pyproject.toml lists (the list names the two mapped
    folders, so it cannot be found automatically): a new subpackage must be added there."""
    tomllib = pytest.importorskip("tomllib")  # Python 3.11+
    tool = tomllib.loads((REPO / "pyproject.toml").read_text())["tool"]["setuptools"]
    folders = {".".join(path.relative_to(REPO).parts)
               for path in [REPO / "musclelab", *(REPO / "musclelab").rglob("*")]
               if path.is_dir() and path.name != "__pycache__"
               and all(part.isidentifier() for part in path.relative_to(REPO).parts)
               and any(p.is_file() for p in path.rglob("*"))}
    missing = folders - set(tool["packages"])
    assert not missing, f"add {sorted(missing)} to [tool.setuptools] packages in pyproject.toml"
    assert set(tool["packages"]) - folders == set(SHIPPED)
    assert tool["package-dir"] == SHIPPED
    assert tool["package-data"]["musclelab.notebooks"] == ["*.ipynb"]  # every notebook
    assert tool["package-data"]["musclelab.docs"] == ["*.md"]


def test_the_defaults_are_the_notebooks_and_the_model_page_of_this_install():
    """Here (an editable install, or the checkout on sys.path) they are the checkout's own."""
    assert resources.notebooks_dir().resolve() == REPO / "notebooks"
    assert resources.app_notebook().read_bytes() == (REPO / "notebooks" / "app.ipynb").read_bytes()
    assert resources.model_markdown().resolve() == REPO / "docs" / "model.md"
    assert resources.api_markdown().resolve() == REPO / "docs" / "api.md"
    parser = build_parser()
    serve = parser.parse_args(["serve"])
    assert serve.notebook == resources.app_notebook()
    export = parser.parse_args(["export-html"])
    assert Path(export.notebooks) == resources.notebooks_dir()
    assert Path(export.model) == resources.model_markdown()


def test_an_installed_copy_comes_before_the_checkout(tmp_path, monkeypatch):
    package = tmp_path / "site-packages" / "musclelab"
    (package / "notebooks").mkdir(parents=True)
    monkeypatch.setattr(resources, "files", lambda name: package)
    assert resources.notebooks_dir() == package / "notebooks"
    assert resources.docs_dir() == tmp_path / "site-packages" / "docs"  # no copy: beside it


# --- the wheel, installed outside the checkout (slow) -----------------------------------------


def _run(cmd, *, log: Path, timeout: float, cwd: Path, env=None) -> None:
    """Run ``cmd``, its output appended to ``log``; fail with the log's tail if it fails."""
    log.parent.mkdir(parents=True, exist_ok=True)
    with open(log, "ab") as out:
        out.write(("$ " + " ".join(map(str, cmd)) + "\n").encode())
        out.flush()
        done = subprocess.run(cmd, cwd=cwd, env=env, stdout=out, stderr=subprocess.STDOUT,
                              stdin=subprocess.DEVNULL, timeout=timeout)
    if done.returncode:
        tail = "\n".join(log.read_text(errors="replace").splitlines()[-40:])
        raise AssertionError(f"{cmd[:3]} failed (exit {done.returncode}):\n{tail}")


@pytest.fixture(scope="module")
def wheel(tmp_path_factory) -> Path:
    """The wheel `python -m build` makes of the files git would commit (via the sdist)."""
    base = tmp_path_factory.mktemp("wheel")
    repo = binder_env.copy_repository(base / "repo")
    dist = base / "dist"
    log = ARTIFACTS / "wheel-build.log"
    log.unlink(missing_ok=True)
    _run([sys.executable, "-m", "build", "--outdir", str(dist), str(repo)], log=log,
         timeout=BUILD_TIMEOUT_S, cwd=base)
    (found,) = dist.glob("musclelab-*.whl")
    return found


@pytest.fixture(scope="module")
def installed(wheel, tmp_path_factory):
    """A fresh venv with the wheel (its dependencies: this environment's packages, see the
    module docstring), and a folder outside the checkout to work in."""
    base = tmp_path_factory.mktemp("installed")
    venv = base / "venv"
    log = ARTIFACTS / "wheel-pip.log"
    log.unlink(missing_ok=True)
    _run([sys.executable, "-m", "venv", str(venv)], log=log, timeout=PIP_TIMEOUT_S, cwd=base)
    python = str(venv / "bin" / "python")
    _run([python, "-m", "pip", "install", *binder_env.PIP_QUICK, "--no-deps", str(wheel)],
         log=log, timeout=PIP_TIMEOUT_S, cwd=base)
    site_packages = Path(subprocess.run(
        [python, "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
        capture_output=True, text=True, check=True).stdout.strip())
    (site_packages / "test-dependencies.pth").write_text(
        "".join(f"{path}\n" for path in {sysconfig.get_paths()["purelib"],
                                         sysconfig.get_paths()["platlib"]}))
    work = base / "elsewhere"
    work.mkdir()
    env = isolated_jupyter_env(base / "jupyter")
    env.pop("PYTHONPATH", None)
    env["PATH"] = f"{venv / 'bin'}{os.pathsep}{env.get('PATH', '')}"
    env["VIRTUAL_ENV"] = str(venv)
    # the dependencies' Jupyter data (Voila's and nbconvert's templates, the widgets' lab
    # extensions) after the venv's own (the wheel's Voila template)
    env["JUPYTER_PATH"] = str(Path(sys.prefix) / "share" / "jupyter")
    return {"venv": venv, "work": work, "env": env}


def _venv_python(installed, code: str) -> str:
    return subprocess.run([str(installed["venv"] / "bin" / "python"), "-c", code],
                          cwd=installed["work"], env=installed["env"], capture_output=True,
                          text=True, check=True).stdout.strip()


@pytest.mark.wheel
def test_the_wheel_carries_every_notebook_and_the_docs(wheel):
    names = set(zipfile.ZipFile(wheel).namelist())
    assert {f"musclelab/notebooks/{n}" for n in NOTEBOOKS} <= names
    assert {f"musclelab/docs/{n}" for n in DOCS} <= names
    assert "musclelab/resources.py" in names
    # the app's Voila template, in the package and as data files for `voila --template`
    for name in ("conf.json", "index.html.j2", "page.html"):
        assert f"musclelab/classroom/jupyter-data/voila/templates/musclelab/{name}" in names
        assert any(n.endswith(f".data/data/share/jupyter/voila/templates/musclelab/{name}")
                   for n in names), name
    assert not [n for n in names if n.startswith(("notebooks/", "docs/", "tests/"))]


@pytest.mark.wheel
def test_the_installed_package_finds_its_own_notebooks_and_model_page(installed):
    found = json.loads(_venv_python(installed, (
        "import json, musclelab; from musclelab import resources as r; print(json.dumps("
        "[musclelab.__file__, str(r.app_notebook()), str(r.model_markdown()), "
        "sorted(p.name for p in r.notebooks_dir().glob('*.ipynb'))]))")))
    package, app, model, notebooks = found
    site_packages = str(installed["venv"] / "lib")
    assert package.startswith(site_packages), package  # not the checkout's
    assert app.startswith(site_packages) and Path(app).is_file(), app
    assert model.startswith(site_packages) and Path(model).is_file(), model
    assert notebooks == NOTEBOOKS


@pytest.mark.wheel
def test_musclelab_serve_from_the_wheel_serves_the_app(installed):
    port = free_port()
    base = f"http://{LOCALHOST}:{port}/"
    cmd = [str(installed["venv"] / "bin" / "musclelab"), "serve", f"--port={port}",
           f"--ip={LOCALHOST}", "--class-size=1"]
    title = json.loads((REPO / "notebooks" / "app.ipynb").read_text())["cells"][0]["source"]
    title = "".join(title).splitlines()[0].removeprefix("# ")
    with running_server(cmd, base + "musclelab/status", env=installed["env"],
                        cwd=installed["work"], log_path=ARTIFACTS / "wheel-serve.log"):
        status, page = _get_until_ok(base, PAGE_TIMEOUT_S)
    assert status == 200
    assert title in html_text.unescape(page), "not the app notebook"
    assert '"application/vnd.jupyter.widget-view+json"' in page
    assert '"text/plain": "App(' in page, "the notebook's output is not the App widget"
    assert "Traceback" not in page


def _get_until_ok(url: str, timeout_s: float) -> tuple[int, str]:
    """GET ``url`` until it answers 200 (a page may wait for the pool's first kernel)."""
    deadline = time.monotonic() + timeout_s
    while True:
        try:
            with urllib.request.urlopen(url, timeout=timeout_s) as response:
                return response.status, response.read().decode("utf-8", errors="replace")
        except (urllib.error.HTTPError, OSError):
            if time.monotonic() > deadline:
                raise
            time.sleep(1.0)


@pytest.mark.wheel
def test_musclelab_export_html_from_the_wheel_writes_the_site(installed, tmp_path):
    if not NODE_MODULES.is_dir():
        reason = f"{NODE_MODULES} is missing: `make test` installs web/package.json there"
        if "CI" in os.environ:
            pytest.fail(f"{reason}; CI is set, so this test must run", pytrace=False)
        pytest.skip(reason)
    out = tmp_path / "site"
    log = ARTIFACTS / "wheel-export-html.log"
    log.unlink(missing_ok=True)
    # the JavaScript is not in the wheel (npm's packages, `make html` installs them)
    _run([str(installed["venv"] / "bin" / "musclelab"), "export-html", "--out", str(out),
          "--node-modules", str(NODE_MODULES)], log=log, timeout=EXPORT_TIMEOUT_S,
         cwd=installed["work"], env=installed["env"])
    index = (out / "index.html").read_text()
    for name in NOTEBOOKS:
        page = f"{Path(name).stem}.html"
        assert (out / page).is_file(), page
        assert f"href='{page}'" in index, page
    model = (REPO / "docs" / "model.md").read_text().splitlines()[0].removeprefix("# ")
    assert f"<title>{model}" in html_text.unescape((out / "model.html").read_text())
    assert (out / "api.html").is_file()
