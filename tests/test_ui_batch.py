"""musclelab.ui.batch: many widgets' changes in one message, which rebuilds the same state.

No browser here: ipywidgets' dummy comm, with ``Widget._send`` recorded. What the front end
does with a batch (deserialize, set every state at once) runs in the browser tests.
"""

from __future__ import annotations

import asyncio

import bqplot as bq
import ipywidgets as widgets
import numpy as np
import pytest
from ipywidgets.widgets.widget import _put_buffers
from threads import run_in_event_loop

import musclelab.ui as mui
from musclelab.ui import batch as batch_module
from musclelab.ui.batch import KIND, BatchChannel, widget_tree


@pytest.fixture
def ready():
    """The kernel's channel, as after its front end has said it is there."""
    channel = batch_module.channel()
    channel.ready = True
    yield channel
    channel.ready = False


def batches(messages):
    """The contents of the batch messages among ``messages``, buffers put back in place."""
    out = []
    for w, msg, buffers in messages:
        if isinstance(w, BatchChannel) and msg.get("method") == "custom":
            content = msg["content"]
            assert content["kind"] == KIND
            _put_buffers(content, content["buffer_paths"], buffers or [])
            out.append(content)
    return out


def ordinary_updates(messages, members):
    ids = {id(m) for m in members}
    return [(w, msg) for w, msg, _ in messages
            if id(w) in ids and msg.get("method") == "update"]


def a_line():
    x, y = bq.LinearScale(), bq.LinearScale()
    return bq.Lines(x=[0.0, 1.0], y=[0.0, 1.0], scales={"x": x, "y": y})


def test_without_a_front_end_changes_go_the_usual_way(sent):
    channel = BatchChannel()  # not ready: no front end has answered
    line, label = a_line(), widgets.HTML("a")
    with channel.hold([line, label]):
        line.y = [1.0, 2.0]
        label.value = "b"
    assert batches(sent) == []
    assert len(ordinary_updates(sent, [line, label])) == 2


def test_changes_leave_in_one_message_that_rebuilds_the_same_state(sent):
    channel = BatchChannel(ready=True)
    line, label, untouched = a_line(), widgets.HTML("a"), widgets.HTML("c")
    new_x, new_y = np.linspace(0.0, 1.0, 7), np.linspace(2.0, 5.0, 7) ** 2
    with channel.hold([line, label, untouched]):
        line.x, line.y = new_x, new_y
        label.value = "b"
    assert ordinary_updates(sent, [line, label, untouched]) == []
    (content,) = batches(sent)
    updates = {u["id"]: u["state"] for u in content["updates"]}
    assert set(updates) == {line.model_id, label.model_id}  # only what changed
    assert updates[label.model_id] == {"value": "b"}
    # what the front end deserializes is what the kernel holds (bqplot's own from_json)
    state = updates[line.model_id]
    assert set(state) == {"x", "y"}
    for name, expected in (("x", new_x), ("y", new_y)):
        from_json = line.trait_metadata(name, "from_json")
        np.testing.assert_array_equal(from_json(state[name], line), expected)
        np.testing.assert_array_equal(getattr(line, name), expected)


def test_a_change_outside_the_members_or_an_outer_hold_sends_its_own_message(sent):
    channel = BatchChannel(ready=True)
    member, outsider, outer = widgets.HTML("a"), widgets.HTML("x"), widgets.HTML("o")
    with outer.hold_sync(), channel.hold([member, outer]):
        member.value = "b"
        outsider.value = "y"
        outer.value = "p"
    (content,) = batches(sent)
    assert [u["id"] for u in content["updates"]] == [member.model_id]
    assert [w for w, _ in ordinary_updates(sent, [outsider, outer])] == [outsider, outer]


def test_an_error_inside_still_sends_what_changed(sent):
    channel = BatchChannel(ready=True)
    label = widgets.HTML("a")
    with pytest.raises(RuntimeError), channel.hold([label]):
        label.value = "b"
        raise RuntimeError("boom")
    (content,) = batches(sent)
    assert content["updates"] == [{"id": label.model_id, "state": {"value": "b"}}]
    assert label._states_to_send == set() and not label._holding_sync


def test_nothing_changed_sends_nothing(sent):
    channel = BatchChannel(ready=True)
    label = widgets.HTML("a")
    with channel.hold([label]):
        label.value = "a"
    assert batches(sent) == [] and ordinary_updates(sent, [label]) == []


def test_widget_tree_reaches_marks_scales_and_children():
    line = a_line()
    fig = bq.Figure(marks=[line], axes=[bq.Axis(scale=line.scales["x"])])
    box = widgets.VBox([widgets.HTML("t"), fig])
    tree = widget_tree(box)
    for w in (box, fig, line, line.scales["x"], line.scales["y"], fig.axes[0], fig.layout):
        assert any(w is t for t in tree)
    assert len({id(t) for t in tree}) == len(tree)


def test_a_slider_move_is_two_messages_for_the_three_figures(ready, sent):
    lab = mui.IsometricLab(defer=0.0)  # the time and speed figures right after the plane
    figures = [w for fig in lab.figures() for w in widget_tree(fig)]
    sent.clear()
    lab.total_length.value = 410.0
    assert ordinary_updates(sent, figures + [lab.status]) == []
    first, second = batches(sent)
    ids = [{u["id"] for u in b["updates"]} for b in (first, second)]
    fl = lab.fig_force_length
    # the force-length plane and the status line first, then the time and speed figures
    assert {fl.load.model_id, fl.trajectory.model_id, fl.points.model_id,
            lab.status.model_id} <= ids[0]
    assert {lab.fig_time.traces[0].model_id, lab.fig_speed.speeds.model_id} <= ids[1]
    assert not ids[0] & ids[1]
    # and the kernel's marks hold what the batches carried
    state = next(u["state"] for u in first["updates"] if u["id"] == fl.points.model_id)
    np.testing.assert_array_equal(
        fl.points.trait_metadata("x", "from_json")(state["x"], fl.points), fl.points.x)


def test_deferred_time_and_speed_figures_come_in_a_second_message(ready, sent):
    async def scenario():
        lab = mui.IsometricLab(defer=0.005)  # as in a kernel: time and speed figures later
        sent.clear()
        lab.total_length.value = 405.0
        (first,) = batches(sent)
        await asyncio.sleep(0.05)
        second = batches(sent)[1]
        ids = [{u["id"] for u in b["updates"]} for b in (first, second)]
        assert lab.fig_force_length.points.model_id in ids[0]
        assert lab.fig_time.traces[0].model_id in ids[1]
        assert lab.fig_time.traces[0].model_id not in ids[0]

    run_in_event_loop(scenario)


def test_a_closed_channel_is_replaced_and_a_closed_member_left_out(sent):
    first = batch_module.channel()
    first.close()
    second = batch_module.channel()
    assert second is not first and second.comm is not None
    channel = BatchChannel(ready=True)
    kept, closed = widgets.HTML("a"), widgets.HTML("b")
    with channel.hold([kept, closed]):
        kept.value = "c"
        closed.value = "d"
        closed.close()  # a change, but no front end to give it to any more
    (content,) = batches(sent)
    assert [u["id"] for u in content["updates"]] == [kept.model_id]
