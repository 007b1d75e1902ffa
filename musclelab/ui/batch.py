"""One widget message for every mark a slider move changes (:class:`BatchChannel`).

ipywidgets sends each changed widget as a message of its own, and bqplot draws each mark's new
data at the browser's next animation frame. When the browser's frame falls between two of a
figure's messages, the figure is complete one frame (~17 ms) later; an update that changes six
marks in three figures is drawn over two or three frames. A :class:`BatchChannel` instead
gathers the state changes of many widgets, made inside :meth:`BatchChannel.hold`, into one
custom message; its front end (a few lines of JavaScript, run by anywidget) deserializes them
with each widget model's own serializers and sets them all in one go, so the browser draws them
in the same frame.

The kernel's widgets keep their state as usual (a page opened later, a saved notebook, an
export see it); only the sending is batched. Until the front end has said it is there
(``ready``), and for widgets outside :meth:`hold`, messages go the usual way.
"""

from __future__ import annotations

from contextlib import contextmanager

import anywidget
import ipywidgets as widgets
import traitlets
from ipywidgets.widgets.widget import _remove_buffers

#: The front end: applies a batch with the models' own deserializers (as ipywidgets does for
#: an ordinary update), then sets every state at once, in the order the kernel listed them.
ESM = """
function putBuffers(obj, paths, buffers) {
  paths.forEach((path, i) => {
    let buffer = buffers[i];
    if (!(buffer instanceof DataView)) {
      buffer = new DataView(buffer instanceof ArrayBuffer ? buffer : buffer.buffer);
    }
    let target = obj;
    for (const key of path.slice(0, -1)) target = target[key];
    target[path[path.length - 1]] = buffer;
  });
}

export default {
  initialize({ model }) {
    const manager = model.widget_manager;
    let chain = Promise.resolve();
    async function apply(content, buffers) {
      putBuffers(content, content.buffer_paths, buffers);
      const targets = await Promise.all(content.updates.map(
        (u) => manager.get_model(u.id).catch(() => null)));  // closed meanwhile: left out
      const states = await Promise.all(content.updates.map((u, i) => targets[i]
        ? targets[i].constructor._deserialize_state(u.state, manager) : null));
      targets.forEach((target, i) => { if (target) target.set_state(states[i]); });
    }
    function onMessage(content, buffers) {
      if (!content || content.kind !== "musclelab-batch") return;
      chain = chain.then(() => apply(content, buffers || []))
        .catch((error) => console.error("musclelab: a batched update failed", error));
    }
    model.on("msg:custom", onMessage);
    model.set("ready", true);
    model.save_changes();
    return () => model.off("msg:custom", onMessage);
  },
};
"""

KIND = "musclelab-batch"


class BatchChannel(anywidget.AnyWidget):
    """Sends the changes of many widgets as one message (see the module docstring).

    It has no view: it only needs to exist in the kernel and in the front end."""

    _esm = ESM
    #: set by the front end once it can apply batches
    ready = traitlets.Bool(False).tag(sync=True)

    @contextmanager
    def hold(self, members):
        """Changes made to ``members`` (widgets) inside this block leave as one message at its
        end, in the order of ``members``.

        A member already holding its sync (an outer ``hold_sync``) is left to send its own
        message then; without a ready front end this is a no-op."""
        if not self.ready or self.comm is None:
            yield
            return
        # What ipywidgets' hold_sync() does, without the message at its end: while
        # _holding_sync is set, a changed trait's name waits in _states_to_send.
        held = [w for w in dict.fromkeys(members) if not w._holding_sync]
        for w in held:
            w._holding_sync = True
        try:
            yield
        finally:
            changed = []
            for w in held:
                w._holding_sync = False
                keys = set(w._states_to_send)
                w._states_to_send.clear()
                if keys and w.comm is not None:
                    changed.append((w, keys))
            updates = [{"id": w.model_id, "state": w.get_state(keys)} for w, keys in changed]
            if updates:
                content, paths, buffers = _remove_buffers({"kind": KIND, "updates": updates})
                content["buffer_paths"] = paths
                self.send(content, buffers)


def widget_tree(root) -> list:
    """``root`` and every widget reachable from it through its synced traits (children,
    marks, scales, axes, layouts, ...), each once."""
    seen: dict[int, widgets.Widget] = {}
    stack = [root]
    while stack:
        w = stack.pop()
        if not isinstance(w, widgets.Widget) or id(w) in seen:
            continue
        seen[id(w)] = w
        for name in w.keys:
            value = getattr(w, name, None)
            if isinstance(value, widgets.Widget):
                stack.append(value)
            elif isinstance(value, (list, tuple)):
                stack.extend(v for v in value if isinstance(v, widgets.Widget))
            elif isinstance(value, dict):
                stack.extend(v for v in value.values() if isinstance(v, widgets.Widget))
    return list(seen.values())


_channel: BatchChannel | None = None


def channel() -> BatchChannel:
    """The kernel's one channel, created on first use (again if it was closed)."""
    global _channel
    if _channel is None or _channel.comm is None:
        _channel = BatchChannel()
    return _channel
