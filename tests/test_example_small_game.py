"""examples/small_game.py (issue #29's example game): its own systems on fake worlds, the
game played headless through engine.testing's input helpers (walk into a tree, warm up by
the fire, click a mushroom), and its tick benchmark from the command line."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np
import pytest

import engine as ng
from engine.bench.tick_modules import load_tick_module
from engine.bench.ticks import TICK_BENCHMARKS, TICK_COUNTS, TICK_MODULES
from engine.gui.state import GuiState
from engine.resources import MouseEvent
from engine.screen import world_to_screen
from engine.testing import click, hold_key, make_world, release_key, run_frames, tick
from tests.conftest import require_gl
from tests.helpers import run_example_headless

SCRIPT = Path(__file__).resolve().parents[1] / "examples" / "small_game.py"
MODULE = "tick_bench_small_game"  # the name engine.bench's --module loads a file under


@pytest.fixture(scope="module")
def small_game():
    """The script imported as ``ticks --module`` imports it (so the CLI test's own load
    replaces this one's registration instead of clashing with it); its row is taken out of
    the tick table afterwards."""
    assert load_tick_module(str(SCRIPT)) == ["mushroom_spin"]
    yield sys.modules[MODULE]
    for name in [n for n, source in TICK_MODULES.items() if source == MODULE]:
        for table in (TICK_BENCHMARKS, TICK_COUNTS, TICK_MODULES):
            table.pop(name, None)
    sys.modules.pop(MODULE, None)


def _turned(world, entity) -> float:
    """How far (degrees) an entity is turned about +Y, from its rotation quaternion."""
    x, y, z, w = world.component(entity, ng.Transform).rotation
    assert abs(x) < 1e-6 and abs(z) < 1e-6
    return float(np.degrees(2 * np.arctan2(y, w))) % 360.0


def test_the_spin_system_turns_every_mushroom_and_follows_mushrooms_coming_and_going(
    small_game,
):
    world = make_world()
    mushrooms = [
        world.create_entity(ng.Transform(position=(i, 0.0, -i)), small_game.Mushroom())
        for i in range(3)
    ]
    other = world.create_entity(ng.Transform(position=(5.0, 0.0, 0.0)))
    spin = small_game.MushroomSpinSystem()
    tick(world, spin, steps=60)  # one second
    for entity in mushrooms:
        expected = (small_game.SPIN * 1.0 + 37.0 * entity) % 360.0
        assert _turned(world, entity) == pytest.approx(expected, abs=1e-3)
    assert tuple(world.component(mushrooms[2], ng.Transform).position) == (2.0, 0.0, -2.0)
    assert tuple(world.component(other, ng.Transform).rotation) == (0.0, 0.0, 0.0, 1.0)
    world.delete_entity(mushrooms[0])
    late = world.create_entity(ng.Transform(), small_game.Mushroom())
    tick(world, spin, steps=1)  # a new mushroom turns from its first step
    assert _turned(world, late) > 0.0
    fast, naive = make_world(), make_world()  # the benchmark's naive version: the same turn
    ours = [fast.create_entity(ng.Transform(), small_game.Mushroom()) for _ in range(3)]
    theirs = [naive.create_entity(ng.Transform(), small_game.Mushroom()) for _ in range(3)]
    tick(fast, small_game.MushroomSpinSystem())
    small_game.spin_naive(naive)
    assert [_turned(naive, e) for e in theirs] == pytest.approx([_turned(fast, e) for e in ours])


def test_a_click_on_a_mushroom_picks_it_and_the_counter_goes_up(small_game):
    world = make_world((256, 256))
    camera = world.create_entity(ng.Transform(position=(0.0, 1.0, 3.0)), ng.Camera())
    world.component(camera, ng.Transform).look_at((0.0, 0.1, 0.0))
    world.resource(ng.ActiveCamera).entity = camera
    model = small_game.mushroom_model()
    mushroom = world.create_entity(ng.Transform(), ng.MeshRenderer(model), small_game.Mushroom())
    counter = world.create_entity(ng.TextLabel())
    picker = small_game.MushroomPicker(counter)
    inp = world.resource(ng.Input)
    inp.mouse_events.append(MouseEvent("press", "left", 5.0, 5.0))  # the sky: nothing
    tick(world, picker)
    assert world.entity_exists(mushroom)
    assert world.component(counter, ng.TextLabel).text == "Mushrooms: 0"
    x, y = world_to_screen(world, (0.0, 0.15, 0.0))
    inp.mouse_events.append(MouseEvent("press", "left", float(x), float(y)))
    tick(world, picker)
    assert not world.entity_exists(mushroom)
    assert picker.picked == 1
    assert world.component(counter, ng.TextLabel).text == "Mushrooms: 1"


def _run_until(app, done, frames: int) -> None:
    """Run frames one at a time until ``done()`` or ``frames`` have run."""
    for _ in range(frames):
        if done():
            return
        run_frames(app)


@pytest.mark.gl
def test_the_game_played_headless_through_the_input_helpers(small_game):
    require_gl()
    app = ng.App(size=(320, 240), headless=True, strict=True)
    try:
        game = small_game.build(app)
        world = app.world
        run_frames(app, 2)

        # A click on a mushroom, found on screen where app.world_to_screen says it shows.
        mushrooms = world.entities_with(small_game.Mushroom)
        places = {
            m: app.world_to_screen(world.component(m, ng.Transform).position) for m in mushrooms
        }
        target, (x, y) = next(
            (m, p)
            for m, p in places.items()
            if np.isfinite(p).all() and (hit := app.pick(*p)) and hit.entity == m
        )
        click(app, x, y)
        run_frames(app)
        assert not world.entity_exists(target)
        assert world.component(game.counter, ng.TextLabel).text == "Mushrooms: 1"

        # W walks the hiker towards the tree ahead, until its trunk stops him.
        hiker = world.component(game.hiker, ng.Transform)
        animator = world.component(game.hiker, ng.Animator)
        start = hiker.position.copy()
        hold_key(app, "w")
        run_frames(app, 30)
        assert animator.current.name == "walk"
        trail = [hiker.position[2]]
        for _ in range(60):  # ten frames at a time, until he stops
            run_frames(app, 10)
            trail.append(hiker.position[2])
            if abs(trail[-1] - trail[-2]) < 1e-3:
                break
        trunk = world.component(game.tree, ng.Transform).position[2] - small_game.TRUNK.radius
        reach = world.component(game.hiker, ng.CharacterController).radius
        assert trail[-1] - start[2] > 3.0  # it walked...
        assert trunk - reach - 0.05 < trail[-1] < trunk - reach + 0.01  # ...to the trunk
        assert animator.current.name == "idle"  # blocked, with W still down
        release_key(app, "w")

        # D turns him right until he faces the campfire; W walks him into its trigger.
        controller = world.component(game.hiker, ng.CharacterController)
        to_fire = world.component(game.fire, ng.Transform).position - hiker.position
        bearing = np.degrees(np.arctan2(to_fire[0], to_fire[2]))  # yaw 0 faces +Z

        def facing_fire() -> bool:
            return abs((controller.yaw - bearing + 180.0) % 360.0 - 180.0) < 1.5

        hold_key(app, "d")
        _run_until(app, facing_fire, 150)
        release_key(app, "d")
        assert facing_fire()
        line = world.component(game.line, ng.GuiNode)
        assert not line.visible
        hold_key(app, "w")
        _run_until(app, lambda: line.visible, 300)
        release_key(app, "w")
        assert (game.fire, game.hiker) in world.resource(ng.TriggerEvents).inside
        assert line.visible
        warmth = next(s for s in app.scheduler.systems if isinstance(s, small_game.Warmth))
        assert warmth.flames.rate == pytest.approx(2.5 * warmth.rate)  # the fire flares up

        # The button scatters ten more mushrooms round him.
        before = len(world.entities_with(small_game.Mushroom))
        button = next(e for e, _ in world.get_component(ng.GuiButton))
        click(app, *world.resource(GuiState).rect(button).centre)
        run_frames(app)
        assert len(world.entities_with(small_game.Mushroom)) == before + 10
    finally:
        app.close()


def test_its_system_is_a_row_of_the_tick_benchmark(small_game, tmp_path, capsys):
    from engine.bench.__main__ import main

    out = tmp_path / "ticks.json"
    args = ["ticks", "--module", str(SCRIPT), "--only-module", "--counts", "50", "--repeats", "2"]
    assert main([*args, "--json", str(out)]) == 0
    rows = json.loads(out.read_text())
    assert [(r["system"], r["entities"]) for r in rows] == [("mushroom_spin", 50)]
    assert rows[0]["ms"] > 0 and rows[0]["naive_ms"] > 0
    assert "mushroom_spin" in capsys.readouterr().out


@pytest.mark.gl
def test_the_script_runs_headless_and_writes_its_screenshot(tmp_path):
    require_gl()
    run_example_headless(SCRIPT, "--screenshot", tmp_path)
