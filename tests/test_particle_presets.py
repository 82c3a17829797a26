"""Particle presets without GL: the procedural atlases, the preset emitters' settings and
motion, the firelight's flicker, and the campfire and falling leaves the demo adds."""

import numpy as np
import pytest

from engine.components import Emitter, PointLight, Transform
from engine.components.light import FlickerLight
from engine.particles import atlases, presets
from engine.particles.flicker import flicker_signal
from engine.systems.flicker import FlickerSystem
from engine.systems.particles import ParticleSystem
from engine.testing import FakeApp, make_world, tick

ATLASES = {
    "fire": (atlases.fire_atlas, (256, 256), atlases.FIRE_ATLAS),
    "smoke": (atlases.smoke_atlas, (256, 256), atlases.SMOKE_ATLAS),
    "leaves": (atlases.leaf_atlas, (128, 128), atlases.LEAF_ATLAS),
}


def _cells(pixels: np.ndarray, atlas: tuple[int, int]) -> list[np.ndarray]:
    rows, columns = atlas
    h, w = pixels.shape[0] // rows, pixels.shape[1] // columns
    return [
        pixels[r * h : (r + 1) * h, c * w : (c + 1) * w]
        for r in range(rows)
        for c in range(columns)
    ]


@pytest.mark.parametrize("name", sorted(ATLASES))
def test_atlas_cells_are_drawn_and_transparent_at_their_borders(name):
    make, size, atlas = ATLASES[name]
    image = make(seed=3)
    assert image.pixels.shape == (*size, 4) and image.pixels.dtype == np.uint8
    for index, cell in enumerate(_cells(image.pixels, atlas)):
        alpha = cell[..., 3]
        border = np.concatenate([alpha[0], alpha[-1], alpha[:, 0], alpha[:, -1]])
        assert border.max() == 0, f"{name} frame {index} bleeds into its neighbours"
        assert alpha.max() > 150, f"{name} frame {index} is empty"


@pytest.mark.parametrize("name", sorted(ATLASES))
def test_atlases_repeat_for_a_seed_and_vary_between_seeds(name):
    make = ATLASES[name][0]
    first, again, other = make(seed=5), make(seed=5), make(seed=6)
    assert np.array_equal(first.pixels, again.pixels)
    assert not np.array_equal(first.pixels, other.pixels)


def test_flame_is_hottest_in_its_core_and_breaks_up_late():
    cells = _cells(atlases.fire_atlas(0).pixels.astype(float), atlases.FIRE_ATLAS)
    young, old = cells[3], cells[14]
    core = young[young[..., 3] > 240]
    rim = young[(young[..., 3] > 20) & (young[..., 3] < 120)]
    assert core[:, 0].mean() > 240 and core[:, 1].mean() > 170  # white-yellow
    assert rim[:, 1].mean() < core[:, 1].mean() - 40  # orange to red at the edges
    assert (rim[:, 0] >= rim[:, 1]).all() and (rim[:, 1] >= rim[:, 2]).all()
    assert (old[..., 3] > 20).sum() < 0.7 * (young[..., 3] > 20).sum()  # wisps, not a tongue


def test_smoke_is_grey_and_soft():
    pixels = atlases.smoke_atlas(0).pixels.astype(int)
    seen = pixels[pixels[..., 3] > 10]
    assert np.abs(seen[:, 0] - seen[:, 2]).max() < 12  # no hue
    assert 130 < seen[:, :3].mean() < 250
    cell = _cells(pixels, atlases.SMOKE_ATLAS)[2][..., 3]
    assert np.abs(np.diff(cell, axis=1)).max() < 60  # no hard edges


def test_leaves_are_cut_clean_and_keep_their_colour_behind_the_cut():
    pixels = atlases.leaf_atlas(0).pixels
    alpha = pixels[..., 3]
    partial = (alpha > 10) & (alpha < 245)
    assert partial.sum() < 0.25 * (alpha > 10).sum()  # a pixel of antialiasing round the rim
    solid = alpha >= 245
    near = np.zeros_like(solid)  # within a pixel of a solid texel
    for dy, dx in ((0, 1), (0, -1), (1, 0), (-1, 0), (1, 1), (-1, -1), (1, -1), (-1, 1)):
        near |= np.roll(solid, (dy, dx), axis=(0, 1))
    assert near[partial].mean() > 0.9, "soft edges wider than a pixel"
    clear = pixels[alpha == 0]
    assert clear[:, :3].mean() > 20  # the leaf's tone, not black, so mipmaps do not darken
    cells = atlases.leaf_cells(atlases.leaf_atlas(0))
    assert len(cells) == len(atlases.LEAF_KINDS) and all(c.width == 64 for c in cells)
    hues = [c.pixels[c.pixels[..., 3] > 200][:, :3].mean(0) for c in cells]
    assert len({tuple(np.round(h, -1)) for h in hues}) == len(cells)  # four colours


def test_spark_is_a_round_glow():
    alpha = atlases.spark_texture().pixels[..., 3].astype(int)
    assert max(alpha[0].max(), alpha[-1].max(), alpha[:, 0].max(), alpha[:, -1].max()) == 0
    assert alpha.max() > 200 and np.array_equal(alpha, alpha.T)  # round: the same turned


def _emitters() -> dict[str, Emitter]:
    made = {"fire": presets.fire(1), "smoke": presets.smoke(1), "sparks": presets.sparks(1)}
    made.update({f"leaf{k}": e for k, e in enumerate(presets.falling_leaves(1))})
    return made


@pytest.mark.parametrize("name", sorted(_emitters()))
def test_presets_fade_in_and_out(name):
    emitter = _emitters()[name]
    alpha = emitter.color_over_life.at(np.array([0.0, 0.5, 1.0]))[:, 3]
    assert alpha[-1] == 0.0, "particles must be gone by their death"
    assert alpha[1] > 0.0
    assert emitter.texture is not None
    assert emitter.max_particles >= emitter.rate * emitter.lifetime[1]


def test_fire_glows_and_dies_young_and_smoke_lingers_grey_and_see_through():
    """What each preset looks like, measured on its particles and its curves over life
    rather than read back from its settings."""
    fire, smoke, sparks = presets.fire(), presets.smoke(), presets.sparks()
    assert fire.blend == sparks.blend == "additive" and not fire.lit  # they add light
    assert smoke.blend == "alpha" and smoke.lit  # smoke hides what is behind, lit by the sky
    *_, fire_age = _run(fire, 360)
    *_, smoke_age = _run(smoke, 360)
    assert fire_age.max() < 1.5 < 2.5 < smoke_age.max()  # tongues of flame, a lingering plume
    life = np.linspace(0, 1, 41)
    alpha = smoke.color_over_life.at(life)[:, 3]
    assert 0.2 < alpha.max() <= 0.6  # never opaque
    assert np.ptp(smoke.color_over_life.at(life)[:, :3], axis=1).max() < 0.05  # grey
    sizes = fire.size_over_life.at(np.linspace(0, 1, 11))[:, 0]
    assert sizes.argmax() not in (0, 10)  # grows, then shrinks
    rows, columns = fire.atlas
    assert 1 < fire.frames <= rows * columns  # it plays through cells its atlas has
    assert sparks.size[1] < fire.size[0]  # sparks are specks beside the flames
    big = presets.fire(scale=2.0)
    assert big.rate > fire.rate and big.size[1] == pytest.approx(2 * fire.size[1])
    assert presets.fire(4).texture is presets.fire(4).texture  # shared per seed


def _run(emitter: Emitter, steps: int, position=(0.0, 0.0, 0.0)):
    world = make_world()
    world.create_entity(Transform(position=position), emitter)
    tick(world, ParticleSystem(), steps=steps)
    state = emitter.state
    return state.alive("position"), state.alive("velocity"), state.alive("age")


def test_fire_rises_fast_then_slows():
    position, velocity, age = _run(presets.fire(2), 60)
    assert 30 < len(age) < 90
    assert (velocity[:, 1] > 0).all() and (position[:, 1] > -0.3).all()
    young, old = age < 0.15, age > 0.45
    assert velocity[young, 1].mean() > 1.5 * velocity[old, 1].mean()  # drag slows them
    assert position[old, 1].mean() > position[young, 1].mean() + 0.3
    assert np.abs(position[:, [0, 2]]).max() < 0.6  # a tight column


def test_smoke_rises_and_drifts_downwind():
    position, velocity, age = _run(presets.smoke(2, drift=(0.3, 0.0)), 300)
    old = age > 2.0
    assert old.sum() > 5
    assert position[old, 1].mean() > 1.0
    assert position[old, 0].mean() > 0.15  # leaning with the drift
    assert (velocity[:, 1] > 0).all()


def test_leaves_fall_slowly_and_reach_the_ground_as_they_die():
    height = 3.0
    emitters = presets.falling_leaves(4, area=(1.0, 1.0), height=height, rate=20.0)
    assert len(emitters) == len(atlases.LEAF_KINDS)
    assert len({id(e.texture) for e in emitters}) == len(emitters)
    world = make_world()
    for emitter in emitters:
        world.create_entity(Transform(position=(0.0, height, 0.0)), emitter)
    dying: list[np.ndarray] = []
    for _ in range(int(emitters[0].lifetime[1] * 60) + 30):
        tick(world, ParticleSystem())
        for emitter in emitters:
            state = emitter.state
            near_end = state.alive("age") > 0.97 * state.alive("life")
            dying.append(state.alive("position")[near_end, 1])
            assert (state.alive("velocity")[:, 1] < 0.05).all()
            assert (np.abs(state.alive("velocity")) < 1.0).all()  # drifting, not dropping
    heights = np.concatenate(dying)
    assert len(heights) > 10
    assert np.abs(heights).max() < 0.8  # they fade out about where they land


def _flicker_world(seed: int):
    world = make_world()
    flicker = FlickerLight(intensity=2.0, color=(1.0, 0.6, 0.3), amount=0.3, seed=seed)
    light = PointLight(color=flicker.color, intensity=flicker.intensity)
    world.create_entity(Transform(), light, flicker)
    return world, light


def _intensities(seed: int, steps: int = 300) -> tuple[np.ndarray, np.ndarray]:
    world, light = _flicker_world(seed)
    values, colours = [], []
    for _ in range(steps):
        tick(world, FlickerSystem())
        values.append(light.intensity)
        colours.append(light.color)
    return np.array(values), np.array(colours)


def test_flicker_wanders_within_its_bounds():
    values, colours = _intensities(seed=1)
    assert values.min() >= 2.0 * 0.7 - 1e-9 and values.max() <= 2.0 * 1.3 + 1e-9
    assert values.std() > 0.08 and np.ptp(values) > 0.4  # visibly flickering
    assert np.abs(np.diff(values)).max() < 0.25  # smooth: no jumps from one step to the next
    assert (colours[:, 0] == 1.0).all() and (colours[:, 1:] <= [0.6, 0.3]).all()
    assert (colours >= 0.0).all() and np.ptp(colours[:, 2]) > 0.0  # redder in the dips


def test_flicker_repeats_for_a_seed():
    first, _ = _intensities(seed=2, steps=120)
    again, _ = _intensities(seed=2, steps=120)
    other, _ = _intensities(seed=3, steps=120)
    assert np.array_equal(first, again)
    assert not np.allclose(first, other)
    times = np.linspace(0.0, 30.0, 2000)
    assert np.array_equal(flicker_signal(times, 7), flicker_signal(times, 7))
    assert np.abs(flicker_signal(times, 7)).max() <= 1.0


def test_flicker_rejects_nonsense():
    with pytest.raises(ValueError):
        FlickerLight(amount=1.5)
    with pytest.raises(ValueError):
        FlickerLight(intensity=-1.0)


def test_campfire_adds_its_model_flames_smoke_sparks_and_one_flicker_system():
    from game.campfire import add_campfire, campfire_model

    app = FakeApp()
    fire = add_campfire(app, (1.0, 2.0, 3.0), seed=1)
    add_campfire(app, (8.0, 2.0, 3.0), seed=2)
    world = app.world
    assert sum(isinstance(s, FlickerSystem) for s in app.systems) == 1
    assert world.component(fire.fire, Emitter).blend == "additive"
    assert world.component(fire.smoke, Emitter).lit
    light = world.component(fire.light, Transform).position
    assert light[1] > 2.3 and np.allclose(light[[0, 2]], (1.0, 3.0))
    assert world.component(fire.smoke, Transform).position[1] > light[1]
    assert world.try_component(fire.light, FlickerLight) is not None
    triangles = sum(p.mesh.triangle_count for p in campfire_model(1).parts)
    assert 200 <= triangles <= 1200
    assert campfire_model(1) is campfire_model(1)
    tick(world, [ParticleSystem(), *app.systems], steps=30)
    assert world.component(fire.fire, Emitter).count > 10
    assert world.component(fire.light, PointLight).intensity != pytest.approx(1.8, abs=1e-6)


def test_falling_leaves_start_in_a_broadleaf_crown():
    from game import models
    from game.campfire import add_falling_leaves, crown_box

    tree = models.broadleaf_tree(0)
    centre, half = crown_box(tree)
    app = FakeApp()
    entities = add_falling_leaves(app, (10.0, 1.0, -4.0), tree=tree, seed=0)
    assert len(entities) == len(atlases.LEAF_KINDS)
    for entity in entities:
        position = app.world.component(entity, Transform).position
        assert centre[1] - half[1] < position[1] - 1.0 < centre[1]  # the crown's lower half
        emitter = app.world.component(entity, Emitter)
        assert emitter.volume == "box" and emitter.extent[0] < half[0]


def test_a_new_campfire_is_already_burning_and_its_smoke_risen():
    from engine.components.particles import Emitter
    from engine.testing import FakeApp
    from game.campfire import SMOKE_HEIGHT, add_campfire

    app = FakeApp()
    fire = add_campfire(app, (0.0, 0.0, 0.0), seed=3)
    flames = app.world.component(fire.fire, Emitter)
    smoke = app.world.component(fire.smoke, Emitter)
    assert flames.count > 20  # in full flow before its first step
    assert smoke.state.alive("position")[:, 1].max() > SMOKE_HEIGHT + 1.5
