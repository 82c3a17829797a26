"""GUI text without GL: text boxes (focus, typing, editing keys, scrolling) and glyph layout
in a tiny fake font."""

import numpy as np
import pytest

from engine.components.gui import (
    GuiButton,
    GuiNode,
    TextBox,
)
from engine.frame.gui import QuadLayer, TextLayer
from engine.gui import Place, Rect, caret_positions, layout_text
from tests.gui_harness import FONT, Gui, fake_font

# text boxes


def _box(gui, **kwargs):
    entity = gui.node(Place(10, 10, 200, 30), TextBox(**kwargs))
    return entity, gui.world.component(entity, TextBox)


def type_keys(gui, text="", keys=()):
    gui.input.text = text
    gui.input.keys_pressed.update(keys)
    gui.input.keys_down.update(keys)
    gui.frame()
    gui.input.keys_down.difference_update(keys)  # released


def test_a_click_focuses_a_text_box_and_a_click_elsewhere_unfocuses_it():
    gui = Gui()
    entity, box = _box(gui)
    other = gui.node(Place(10, 100, 100, 30), GuiButton())
    gui.click(50, 20)
    assert box.focused and gui.state.focused == entity
    gui.click(300, 250)  # the world
    assert not box.focused and gui.state.focused is None
    gui.click(50, 20)
    gui.click(50, 110)  # another widget
    assert not box.focused and gui.state.focused is None
    assert gui.state.hovered == other


def test_typing_goes_into_the_focused_box_and_not_to_the_game():
    gui = Gui()
    _, box = _box(gui)
    gui.click(50, 20)
    gui.input.text = "wA"
    gui.input.keys_down.update({"w", "left_shift", "f5"})
    gui.input.keys_pressed.update({"w", "f5"})
    gui.schedule.run_input(gui.world)
    assert box.text == "wA" and box.caret == 2
    assert gui.input.text == ""
    assert gui.input.keys_down == {"f5"} and gui.input.keys_pressed == {"f5"}


def test_an_unfocused_box_leaves_the_keys_alone():
    gui = Gui()
    _, box = _box(gui)
    gui.input.text = "w"
    gui.input.keys_down.add("w")
    gui.input.keys_pressed.add("w")
    gui.schedule.run_input(gui.world)
    assert box.text == "" and "w" in gui.input.keys_down and "w" in gui.input.keys_pressed
    assert gui.input.text == "w"


def test_editing_keys_move_the_caret_and_remove_characters():
    gui = Gui()
    _, box = _box(gui, text="hello", max_length=6)
    gui.click(205, 20)  # past the end: the caret at the end
    assert box.caret == 5
    type_keys(gui, keys=["left"])
    type_keys(gui, keys=["left"])
    assert box.caret == 3
    type_keys(gui, keys=["backspace"])
    assert (box.text, box.caret) == ("helo", 2)
    type_keys(gui, keys=["delete"])
    assert (box.text, box.caret) == ("heo", 2)
    type_keys(gui, keys=["home"])
    assert box.caret == 0
    type_keys(gui, keys=["backspace"])
    assert (box.text, box.caret) == ("heo", 0)
    type_keys(gui, "X")
    assert (box.text, box.caret) == ("Xheo", 1)
    type_keys(gui, keys=["end"])
    type_keys(gui, keys=["delete"])
    assert (box.text, box.caret) == ("Xheo", 4)
    type_keys(gui, keys=["right"])
    assert box.caret == 4
    type_keys(gui, "abc")  # max_length 6
    assert (box.text, box.caret) == ("Xheoab", 6)
    type_keys(gui, "\r\t\x7f")  # control characters are not text
    assert box.text == "Xheoab"


def test_enter_calls_on_enter_and_escape_unfocuses():
    gui = Gui()
    entered = []
    entity, box = _box(gui, on_enter=lambda e, text: entered.append((e, text)))
    gui.click(50, 20)
    type_keys(gui, "AB", ["enter"])
    assert entered == [(entity, "AB")] and box.entered
    gui.frame()
    assert not box.entered
    type_keys(gui, keys=["escape"])
    assert not box.focused and gui.state.focused is None
    assert "escape" not in gui.input.keys_pressed


def test_a_click_puts_the_caret_nearest_the_mouse():
    gui = Gui()
    _, box = _box(gui, text="AAAA", size_px=10, padding=6)  # carets at 0, 7, 14, 21, 28
    gui.click(10 + 6 + 15, 20)
    assert box.caret == 2
    gui.click(10 + 6 + 1, 20)
    assert box.caret == 0


def test_focus_set_by_a_script_moves_and_a_hidden_box_loses_it():
    gui = Gui()
    first, box1 = _box(gui)
    second = gui.node(Place(10, 100, 200, 30), TextBox())
    box2 = gui.world.component(second, TextBox)
    gui.click(50, 20)
    box2.focused = True
    gui.frame()
    assert gui.state.focused == second and not box1.focused
    gui.world.component(second, GuiNode).visible = False
    gui.frame()
    assert gui.state.focused is None and not box2.focused
    assert first != second


def test_a_focused_box_draws_its_caret_and_scrolls_to_keep_it_in_view():
    gui = Gui()
    entity, box = _box(gui, text="AAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAAA", size_px=10)
    gui.click(50, 20)
    type_keys(gui, keys=["end"])
    queue = gui.frame()
    caret = queue.gui.layers[-1]
    assert isinstance(caret, QuadLayer) and len(caret.rects) == 1
    left, top, right, bottom = caret.rects[0]
    assert right - left == box.caret_width and bottom - top == 12
    inner = Rect(10, 10, 210, 40).inset(box.padding)
    assert inner.left <= left and right <= inner.right
    assert gui.state.scroll[entity] > 0
    glyphs = next(layer for layer in queue.gui.layers if isinstance(layer, TextLayer))
    assert glyphs.clip == pytest.approx(tuple(inner))


def test_placeholder_shows_in_its_style_while_empty():
    gui = Gui()
    _, box = _box(gui, placeholder="A")
    queue = gui.frame()
    text = [layer for layer in queue.gui.layers if isinstance(layer, TextLayer)]
    assert len(text) == 1 and text[0].style == box.placeholder_style


# text layout


def test_glyphs_are_placed_by_offset_advance_and_kerning():
    rects, uvs, pages, bounds = layout_text(FONT, "AB", 10)
    np.testing.assert_allclose(rects, [[1, 2, 7, 10], [6, 2, 11, 10]])  # B kerned in by 1
    np.testing.assert_allclose(uvs[0], [0, 0, 6 / 128, 8 / 64])
    np.testing.assert_allclose(uvs[1], [8 / 128, 0, 13 / 128, 8 / 64])
    assert pages.tolist() == [0, 0]
    assert (bounds.width, bounds.height, bounds.lines) == (12, 12, 1)
    rects, _, _, bounds = layout_text(FONT, "AB", 20)  # twice the font's size
    np.testing.assert_allclose(rects, [[2, 4, 14, 20], [12, 4, 22, 20]])
    assert (bounds.width, bounds.height) == (24, 24)


def test_spaces_advance_without_a_rect_and_do_not_count_at_a_line_end():
    rects, _, _, bounds = layout_text(FONT, "A B  ", 10)
    np.testing.assert_allclose(rects, [[1, 2, 7, 10], [10, 2, 15, 10]])
    assert bounds.width == 16


def test_missing_characters_take_the_fallback_glyph():
    rects, uvs, _, _ = layout_text(FONT, "\u00e9A", 10)
    np.testing.assert_allclose(rects, [[0, 2, 5, 10], [7, 2, 13, 10]])
    np.testing.assert_allclose(uvs[0], [24 / 128, 0, 29 / 128, 8 / 64])
    rects, _, _, _ = layout_text(fake_font(fallback=False), "\u00e9A", 10)
    np.testing.assert_allclose(rects, [[4, 2, 10, 10]])  # a space's advance
    rects, _, _, _ = layout_text(fake_font(fallback=False, space=False), "\u00e9A", 10)
    np.testing.assert_allclose(rects, [[1, 2, 7, 10]])  # nothing to show: no room


def test_empty_text_gives_empty_arrays():
    rects, uvs, pages, bounds = layout_text(FONT, "", 10)
    assert rects.shape == (0, 4) and uvs.shape == (0, 4) and pages.shape == (0,)
    assert (bounds.width, bounds.height, bounds.lines) == (0, 0, 0)
    rects, _, _, bounds = layout_text(FONT, "   ", 10)
    assert rects.shape == (0, 4) and bounds.lines == 1 and bounds.width == 0


def test_lines_wrap_at_spaces_and_break_at_newlines():
    rects, _, _, bounds = layout_text(FONT, "AB AB AB", 10, max_width=14)
    assert bounds.lines == 3 and bounds.height == 36 and bounds.width == 12
    np.testing.assert_allclose(rects[::2, :2], [[1, 2], [1, 14], [1, 26]])
    rects, _, _, bounds = layout_text(FONT, "AB AB AB", 10, max_width=30)
    assert bounds.lines == 2 and bounds.width == 27  # "AB AB" fits in 30
    np.testing.assert_allclose(rects[:, 0], [1, 6, 16, 21, 1, 6])
    rects, _, _, bounds = layout_text(FONT, "A\nB", 10)
    np.testing.assert_allclose(rects, [[1, 2, 7, 10], [0, 14, 5, 22]])
    rects, _, _, bounds = layout_text(FONT, "AAAA", 10, max_width=10)
    assert bounds.lines == 1 and bounds.width == 28  # one word wider than the line
    rects, _, _, _ = layout_text(FONT, "A\nA", 10, line_spacing=1.5)
    assert rects[1, 1] == 20


@pytest.mark.parametrize("align, shift", [("left", 0), ("centre", 7.5), ("right", 15)])
def test_each_line_is_aligned_within_the_widest(align, shift):
    rects, _, _, bounds = layout_text(FONT, "AB AB AB", 10, max_width=30, align=align)
    np.testing.assert_allclose(rects[:4, 0], [1, 6, 16, 21])  # the widest line
    np.testing.assert_allclose(rects[4:, 0], [1 + shift, 6 + shift])
    assert bounds.width == 27


def test_glyphs_keep_their_page():
    rects, uvs, pages, _ = layout_text(FONT, "AC", 10)
    assert pages.tolist() == [0, 1]
    np.testing.assert_allclose(uvs[1], [16 / 64, 0, 22 / 64, 9 / 32])
    np.testing.assert_allclose(rects[1], [7, 1, 13, 10])


def test_bad_align_is_refused():
    with pytest.raises(ValueError):
        layout_text(FONT, "A", 10, align="justify")


def test_caret_positions_follow_advances_and_kerning():
    np.testing.assert_allclose(caret_positions(FONT, "AB A", 10), [0, 6, 12, 15, 22])
    np.testing.assert_allclose(caret_positions(FONT, "", 20), [0])
