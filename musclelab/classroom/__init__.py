"""The class server: the app served by Voila for a whole class on one machine.

``musclelab serve`` (``make serve``) runs Voila with kernels that have already run the app,
started ahead one at a time and refilled at a pace the machine can bear, handed out one per
page, and shut down once their student has left. ``import musclelab`` never imports this
package, and importing it imports neither Voila nor the widget libraries.

Modules: ``pool`` (the policy: ready kernels, pacing, handing out, each address's share,
shutting down those whose student left; plain asyncio, no Voila), ``cpu`` (how busy the machine
is, from /proc/stat), ``memory`` (a kernel's memory from /proc, the cap on its address space),
``kernels`` (the pool inside Voila's pre-heated kernel manager; each kernel prepared, watched
and ended with a word to its page), ``server`` (the Voila application: kernel manager, page
handler, websocket filter, status page, options) and ``command`` (the ``musclelab serve``
sub-command). ``jupyter-data/voila/templates/musclelab`` is the page
template: Voila's "lab" without requests to a CDN (a directory name that is not a Python
package name, so that setuptools takes it for data).
"""

from pathlib import Path

# The Jupyter data directory that holds the template (voila/templates/musclelab): put it on
# JUPYTER_PATH where the package is installed in editable mode (regular installs also copy it
# to <prefix>/share/jupyter, see pyproject.toml).
JUPYTER_DATA = Path(__file__).resolve().parent / "jupyter-data"
TEMPLATE = "musclelab"
