"""The GUI without GL: places and anchors (and a resize), groups nested and hidden, draw
order and clips, button presses and clicks, what the GUI takes from the Input and the
frame's layers (text boxes and glyph layout are test_gui_text's)."""

import numpy as np
import pytest

from engine.assets.mesh import ImageData
from engine.bench.gui_ticks import EngineGui, NaiveGui
from engine.bench.ticks import TICK_BENCHMARKS
from engine.components import OrbitController, Transform
from engine.components.gui import (
    GuiButton,
    GuiGroup,
    GuiImage,
    GuiNode,
    GuiPanel,
    PreviewWindow,
    TextBox,
    TextLabel,
)
from engine.frame.gui import QuadLayer, TextLayer
from engine.gui import Place, Rect
from engine.gui.draw import PreviewDraw
from engine.gui.layout import draw_order
from engine.gui.style import TextStyle
from engine.input_events import InputQueue
from engine.resources import Viewport
from engine.systems.camera import CameraSystem
from engine.systems.gui import CapturedButtons
from tests.gui_harness import FONT, Gui

# places


@pytest.mark.parametrize(
    "place, rect",
    [
        (Place(10, 20, 100, 50), (10, 20, 110, 70)),
        (Place(10, 20, 100, 50, anchor="top_right"), (290, 20, 390, 70)),
        (Place(10, 20, 100, 50, anchor="bottom_right"), (290, 230, 390, 280)),
        (Place(10, 20, 100, 50, anchor="bottom_left"), (10, 230, 110, 280)),
        (Place(10, 20, 100, 50, anchor="centre"), (160, 145, 260, 195)),
        (Place(0, 0, 100, 50, anchor="bottom"), (150, 250, 250, 300)),
        (Place(5, 0, 100, 50, anchor="right"), (295, 125, 395, 175)),
        (Place(0.1, 0.2, 0.5, 0.25, units="frac"), (40, 60, 240, 135)),
        (Place("10%", 0, "100%-20", "50%"), (40, 0, 420, 150)),
        (Place("50%+5", "10px", 20, "25%-5"), (205, 10, 225, 80)),
        (Place.fill(8), (8, 8, 392, 292)),
        (Place(10, 20, 100, 50, anchor="top-right"), (290, 20, 390, 70)),
        (Place(10, 20, 100, 50, anchor="center"), (160, 145, 260, 195)),
    ],
)
def test_places_resolve_against_the_window(place, rect):
    assert place.resolve(Rect.window(400, 300)) == pytest.approx(rect)


@pytest.mark.parametrize(
    "kwargs",
    [
        {"anchor": "upper_left"},
        {"units": "em"},
        {"width": -5},
        {"height": "-10%"},
        {"x": "ten"},
        {"y": "%"},
        {"x": True},
        {"width": float("nan")},
    ],
)
def test_bad_places_are_refused_by_name(kwargs):
    with pytest.raises(ValueError):
        Place(**kwargs)


def test_elements_follow_a_window_resize():
    gui = Gui((400, 300))
    corner = gui.node(Place(10, 20, 100, 50, anchor="top_right"), GuiPanel())
    half = gui.node(Place(0, 0, "50%", "50%", anchor="bottom_left"), GuiPanel())
    gui.frame()
    assert gui.rect(corner) == (290, 20, 390, 70)
    assert gui.rect(half) == (0, 150, 200, 300)
    viewport = gui.world.resource(Viewport)
    viewport.width, viewport.height = 800, 600
    queue = gui.frame()
    assert gui.rect(corner) == (690, 20, 790, 70)
    assert gui.rect(half) == (0, 300, 400, 600)
    np.testing.assert_allclose(queue.gui.layers[0].rects, [[690, 20, 790, 70], [0, 300, 400, 600]])


# groups, order, clips


def test_nested_groups_place_children_in_their_parents_and_hide_them():
    gui = Gui()
    outer = gui.node(Place(100, 50, 200, 150), GuiGroup())
    inner = gui.node(Place(10, 10, "50%", "50%"), GuiGroup(), parent=outer)
    button = gui.node(Place(0, 0, 20, 10, anchor="bottom_right"), GuiButton(), parent=inner)
    backdrop = gui.node(Place.fill(), GuiPanel(), parent=outer, order=-1)
    gui.mouse(200, 130)
    queue = gui.frame()
    assert gui.rect(inner) == (110, 60, 210, 135)
    assert gui.rect(button) == (190, 125, 210, 135)
    assert gui.rect(backdrop) == (100, 50, 300, 200)
    assert gui.state.hovered == button
    assert sum(len(layer.rects) for layer in queue.gui.layers) == 2

    gui.world.component(inner, GuiNode).visible = False
    queue = gui.frame()
    assert not gui.state.layout.is_shown(button) and gui.state.layout.is_shown(backdrop)
    assert gui.state.hovered is None
    assert [len(layer.rects) for layer in queue.gui.layers] == [1]

    gui.world.component(inner, GuiNode).visible = True
    gui.world.component(outer, GuiNode).visible = False
    queue = gui.frame()
    assert queue.gui.layers == []
    assert not gui.state.over_gui  # the hidden backdrop blocks nothing either


def test_draw_order_is_parents_first_then_order_then_entity():
    tree = draw_order([1, 2, 3, 4, 5, 6], [None, None, 1, 1, 2, 99], [5, 0, 2, 1, 0, 3])
    entities = [[1, 2, 3, 4, 5, 6][i] for i in tree.index]
    # roots 2 (order 0), 6 (order 3, its parent missing), 1 (order 5); 1's children by order
    assert entities == [2, 5, 6, 1, 4, 3]
    assert tree.depth.tolist() == [0, 1, 0, 0, 1, 1]
    cycle = draw_order([1, 2, 3], [2, 1, None], [0, 0, 0])
    assert cycle.index.tolist() == [2]  # 1 and 2 are each other's parent: never drawn


def test_a_clipping_group_cuts_its_children_for_the_mouse_and_the_frame():
    gui = Gui()
    box = gui.node(Place(0, 0, 100, 100), GuiGroup(clip=True))
    button = gui.node(Place(80, 80, 50, 50), GuiButton(), parent=box)
    gui.mouse(120, 120)
    queue = gui.frame()
    assert gui.state.hovered is None
    assert queue.gui.layers[0].clip == (0, 0, 100, 100)
    gui.mouse(90, 90)
    gui.frame()
    assert gui.state.hovered == button


# buttons


def test_a_click_is_a_press_and_a_release_both_inside():
    gui = Gui()
    clicks = []
    entity = gui.node(Place(10, 10, 100, 40), GuiButton("AB", on_click=clicks.append))
    button = gui.world.component(entity, GuiButton)
    gui.mouse(200, 200)
    gui.frame()
    assert button.state == "released"
    gui.mouse(50, 30)
    gui.frame()
    assert button.state == "hover"
    gui.press()
    assert button.state == "pressed" and clicks == [] and not button.clicked
    gui.release()
    assert clicks == [entity] and button.clicked and button.clicks == 1
    assert button.state == "hover"
    gui.frame()
    assert not button.clicked and button.clicks == 1  # clicked lasts one frame


def test_no_click_when_press_or_release_is_outside():
    gui = Gui()
    clicks = []
    entity = gui.node(Place(10, 10, 100, 40), GuiButton(on_click=clicks.append))
    button = gui.world.component(entity, GuiButton)
    gui.mouse(50, 30)
    gui.press()
    gui.mouse(200, 200)
    gui.frame()
    assert button.state == "released"  # pressed, but the mouse left it
    gui.mouse(50, 30)
    gui.frame()
    assert button.state == "pressed"
    gui.mouse(200, 200)
    gui.release()
    assert clicks == [] and button.clicks == 0
    # pressed outside, released inside
    gui.press()
    gui.mouse(50, 30)
    gui.frame()
    assert button.state == "released"  # a press from elsewhere does not press it
    gui.release()
    assert clicks == [] and not button.clicked


def test_a_disabled_button_neither_hovers_nor_clicks_but_blocks():
    gui = Gui()
    clicks = []
    entity = gui.node(Place(10, 10, 100, 40), GuiButton(on_click=clicks.append, enabled=False))
    gui.click(50, 30)
    button = gui.world.component(entity, GuiButton)
    assert clicks == [] and button.state == "released"
    assert gui.state.over_gui
    queue = gui.frame()
    np.testing.assert_allclose(queue.gui.layers[0].colors[0], button.disabled.color)


def test_button_looks_follow_its_state():
    gui = Gui()
    entity = gui.node(Place(10, 10, 100, 40), GuiButton())
    button = gui.world.component(entity, GuiButton)
    gui.mouse(300, 200)
    assert gui.frame().gui.layers[0].colors[0].tolist() == pytest.approx(button.released.color)
    gui.mouse(50, 30)
    assert gui.frame().gui.layers[0].colors[0].tolist() == pytest.approx(button.hover.color)
    queue = gui.press()
    assert queue.gui.layers[0].colors[0].tolist() == pytest.approx(button.pressed.color)


# what the GUI takes from the Input


def test_a_press_on_the_gui_leaves_no_mouse_button_for_the_controllers():
    gui = Gui()
    gui.node(Place(10, 10, 100, 40), GuiButton())
    camera = gui.world.create_entity(Transform(), OrbitController(sensitivity=1.0))
    orbit = gui.world.component(camera, OrbitController)
    gui.mouse(50, 30)
    gui.input.mouse_buttons.add("left")
    gui.input.mouse_dx = 10.0
    gui.frame(step=CameraSystem())
    assert "left" not in gui.input.mouse_buttons
    assert orbit.yaw == 0.0
    # dragged off the button, the press still belongs to the GUI
    gui.mouse(300, 200)
    gui.input.mouse_dx = 10.0
    gui.frame(step=CameraSystem())
    assert orbit.yaw == 0.0 and "left" not in gui.input.mouse_buttons
    gui.input.mouse_buttons.discard("left")  # the window's release
    gui.frame()
    assert isinstance(gui.input.mouse_buttons, CapturedButtons)
    assert not gui.input.mouse_buttons.held()
    # a press over the world is the camera's
    gui.input.mouse_buttons.add("left")
    gui.input.mouse_dx = 10.0
    gui.frame(step=CameraSystem())
    assert "left" in gui.input.mouse_buttons
    assert orbit.yaw == pytest.approx(-10.0)


def test_scroll_over_the_gui_is_taken_and_labels_and_groups_let_it_through():
    gui = Gui()
    gui.node(Place(10, 10, 100, 40), GuiPanel())
    gui.node(Place(10, 100, 100, 40), TextLabel("A"))
    gui.node(Place(200, 100, 100, 40), GuiGroup())
    gui.node(Place(200, 200, 100, 40), GuiPanel(), blocks=False)
    for x, y, taken in [(50, 30, True), (50, 120, False), (250, 120, False), (250, 220, False)]:
        gui.mouse(x, y)
        gui.input.scroll = 2.0
        gui.schedule.run_input(gui.world)
        assert (gui.input.scroll == 0.0) == taken, (x, y)
        gui.input.end_frame()
        gui.schedule.run(gui.world)


def test_a_plain_set_of_buttons_is_taken_as_the_whole_truth():
    gui = Gui()
    gui.node(Place(10, 10, 100, 40), GuiButton())
    gui.mouse(50, 30)
    gui.input.mouse_buttons = {"left", "right"}
    gui.frame()
    assert set(gui.input.mouse_buttons) == set()
    assert gui.input.mouse_buttons.held() == {"left", "right"}
    gui.input.mouse_buttons = {"right"}  # a script's own assignment: left went up
    gui.frame()
    assert gui.state.held == {"right"}


# the frame


def _small_tree(gui):
    panel = gui.node(Place(0, 0, 400, 300), GuiPanel())
    b1 = gui.node(Place(10, 10, 80, 30), GuiButton("AB"), parent=panel, order=0)
    b2 = gui.node(Place(100, 10, 80, 30), GuiButton("AB"), parent=panel, order=1)
    label = gui.node(Place(10, 60, 80, 20), TextLabel("A"), parent=panel, order=2)
    box = gui.node(Place(10, 200, 150, 30), TextBox(text="A"), parent=panel, order=3)
    return panel, b1, b2, label, box


def test_the_frame_merges_pieces_into_few_layers_in_draw_order():
    gui = Gui()
    _small_tree(gui)
    gui.mouse(390, 290)
    layers = gui.frame().gui.layers
    # the box's text is cut to its inside, so it is a layer of its own
    assert [type(layer) for layer in layers] == [QuadLayer, TextLayer, TextLayer]
    np.testing.assert_allclose(
        layers[0].rects,
        [[0, 0, 400, 300], [10, 10, 90, 40], [100, 10, 180, 40], [10, 200, 160, 230]],
    )
    assert len(layers[1].rects) == 2 + 2 + 1 and layers[1].clip is None
    assert layers[1].font is FONT and layers[1].page == 0
    assert len(layers[2].rects) == 1
    assert layers[2].clip == pytest.approx((16, 206, 154, 224))


def test_later_frames_merge_the_same_and_allocate_no_new_overlap_grid():
    """The overlap grid (0.9 MiB at 1280x720) is kept across frames and emptied each time:
    a frame after the first merges as the first did, and its transient memory is far below
    one grid."""
    import tracemalloc

    gui = Gui(size=(1280, 720))
    _small_tree(gui)
    gui.mouse(1270, 710)
    first = [(type(layer), len(layer.rects)) for layer in gui.frame().gui.layers]
    tracemalloc.start()
    try:
        tracemalloc.reset_peak()
        base = tracemalloc.get_traced_memory()[0]
        later = [(type(layer), len(layer.rects)) for layer in gui.frame().gui.layers]
        peak = tracemalloc.get_traced_memory()[1] - base
    finally:
        tracemalloc.stop()
    assert later == first
    assert peak < 640 * 360 * 4 / 4, f"{peak / 1024:.0f} KiB allocated in a frame"


def test_unmerged_the_frame_has_a_layer_a_piece():
    gui = Gui(merge=False)
    _small_tree(gui)
    layers = gui.frame().gui.layers
    kinds = [type(layer).__name__[0] for layer in layers]
    assert kinds == ["Q", "Q", "T", "Q", "T", "T", "Q", "T"]
    # the label centred in its button: block of width 12, 12 high, in 80 x 30 (scale 1.6)
    b1_text = layers[2]
    assert b1_text.rects[0, 0] == pytest.approx(round(10 + (80 - 12 * 1.6) / 2) + 1.6)


def test_overlapping_pieces_keep_their_order():
    gui = Gui()
    back = gui.node(Place(0, 0, 100, 100), GuiPanel())
    gui.node(Place(10, 10, 80, 20), TextLabel("AB"), parent=back)
    gui.node(Place(0, 0, 100, 100), GuiPanel((1, 0, 0, 1)), parent=back, order=1)  # covers it
    layers = gui.frame().gui.layers
    assert [type(layer) for layer in layers] == [QuadLayer, TextLayer, QuadLayer]


def test_textures_styles_and_pages_get_layers_of_their_own():
    gui = Gui()
    image = ImageData(np.full((4, 4, 4), 255, dtype=np.uint8))
    gui.node(Place(0, 0, 50, 50), GuiPanel())
    gui.node(Place(60, 0, 50, 50), GuiImage(image, uvs=(0, 0, 0.5, 0.5)))
    gui.node(Place(120, 0, 50, 50), TextLabel("AC"))
    gui.node(Place(200, 0, 50, 50), TextLabel("A", style=TextStyle(color=(1, 0, 0, 1))))
    layers = gui.frame().gui.layers
    quads = [layer for layer in layers if isinstance(layer, QuadLayer)]
    texts = [layer for layer in layers if isinstance(layer, TextLayer)]
    assert [q.texture for q in quads] == [None, image]
    np.testing.assert_allclose(quads[1].uvs, [[0, 0, 0.5, 0.5]])
    assert sorted((t.page, t.style.color[1]) for t in texts) == [(0, 0), (0, 1), (1, 1)]


def test_a_label_with_no_font_draws_nothing():
    gui = Gui()
    gui.render.fonts.provider = lambda: None
    gui.node(Place(0, 0, 50, 50), TextLabel("A"))
    assert gui.frame().gui.layers == []
    gui.node(Place(0, 0, 50, 50), TextLabel("A", font=FONT))
    assert len(gui.frame().gui.layers) == 1


def test_a_preview_window_gets_a_placeholder_layer():
    gui = Gui()
    gui.node(Place(0, 0, 400, 300), GuiPanel())
    entity = gui.node(Place(10, 10, 64, 48), PreviewWindow(distance=4.0))
    gui.node(Place(20, 20, 10, 10), GuiPanel(), order=1)  # over the preview
    frame = gui.frame().gui
    assert len(frame.previews) == 1
    preview = frame.previews[0]
    assert isinstance(preview, PreviewDraw)
    assert preview.entity == entity and preview.size == (64, 48)
    assert preview.preview.distance == 4.0
    assert [layer is preview.layer for layer in frame.layers] == [False, True, False]
    np.testing.assert_allclose(preview.layer.rects, [[10, 10, 74, 58]])
    assert preview.layer.texture is None


def test_the_gui_row_of_ticks_agrees_with_its_naive_baseline():
    assert "gui" in TICK_BENCHMARKS
    engine, naive = EngineGui(200), NaiveGui(200)
    try:
        row = {entity: i for i, entity in enumerate(engine.entities)}
        hovered = [(engine.tick(), naive.tick()) for _ in range(120)]
    finally:
        engine.close()
    assert sum(n is not None for _, n in hovered) > 10
    assert all((e is None and n is None) or row.get(e) == n for e, n in hovered)


# events queued between frames


def _queued(gui: Gui) -> InputQueue:
    """An InputQueue applied at the start of each of ``gui``'s frames, as the App does."""
    queue, frame = InputQueue(), gui.frame

    def queued_frame(step=None):
        queue.apply(gui.input)
        return frame(step)

    gui.frame = queued_frame
    return queue


def test_a_press_and_release_between_two_frames_still_click():
    gui = Gui()
    entity = gui.node(Place(10, 10, 100, 40), GuiButton())
    queue = _queued(gui)
    gui.frame()
    queue.mouse_press("left", 50, 30)
    queue.mouse_release("left", 50, 30)
    gui.frame()
    button = gui.world.component(entity, GuiButton)
    assert button.clicks == 1 and button.clicked
    assert gui.input.mouse_events == [] and gui.input.mouse_buttons.held() == set()


def test_each_queued_press_and_release_is_hit_where_it_happened():
    gui = Gui()
    entity = gui.node(Place(10, 10, 100, 40), GuiButton())
    queue = _queued(gui)
    queue.mouse_press("left", 50, 30)
    queue.mouse_release("left", 300, 200)  # let go off the button: no click
    queue.mouse_press("left", 300, 200)  # a press and release in the world: the game's
    queue.mouse_release("left", 302, 200)
    queue.apply(gui.input)
    gui.schedule.run_input(gui.world)  # what the steps of this frame will see
    assert gui.world.component(entity, GuiButton).clicks == 0
    seen = [(e.kind, e.x) for e in gui.input.mouse_events]
    assert seen == [("press", 300.0), ("release", 302.0)]  # the GUI took the first pair
