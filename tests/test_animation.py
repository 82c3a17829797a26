"""Posing without GL: the skeleton's matrices, clips, the Animator's clock and cross-fades,
the AnimationSystem's group posing, and the skinned extraction on a fake world."""

from __future__ import annotations

import math

import numpy as np
import pytest

from engine.animation.clip import AnimationClip, Channel, find_clip
from engine.animation.posing import pose_at
from engine.animation.sampling import Track
from engine.animation.skeleton import SkeletonData, global_matrices, parents_first_order
from engine.assets.mesh import Material, Model, ModelPart
from engine.assets.shapes import box
from engine.components import DirectionalLight, MeshRenderer, Transform
from engine.components.animation import Animator, Skeleton
from engine.errors import AssetError
from engine.systems.animation import AnimationSystem
from engine.testing import extract, make_world, tick
from tests.helpers import bar_model, bend_clip, chain, lift_clip, quat_z


def test_a_three_joint_chain_poses_as_computed_by_hand():
    skeleton = chain()
    world, palette = pose_at(skeleton, [bend_clip()], "bend", 1.0)
    # j1 turns 90 degrees at (0, 1, 0): j2 lands at (-1, 1, 0); j2's own turn adds to j1's.
    np.testing.assert_allclose(world[:, :3, 3], [[0, 0, 0], [0, 1, 0], [-1, 1, 0]], atol=1e-9)
    expected = np.array([[-1.0, 0, 0], [0, -1.0, 0], [0, 0, 1.0]])  # 180 degrees about Z
    np.testing.assert_allclose(world[2, :3, :3], expected, atol=1e-9)
    # A vertex bound to j2 at its bind position (0, 2, 0) follows j2 there.
    vertex = palette[2] @ np.array([0.0, 2.0, 0.0, 1.0])
    np.testing.assert_allclose(vertex[:3], [-1, 1, 0], atol=1e-9)
    # Halfway through, the slerp is 45 degrees per joint.
    world, _ = pose_at(skeleton, [bend_clip()], "bend", 0.5)
    s = math.sqrt(0.5)
    np.testing.assert_allclose(world[2, :3, 3], [-s, 1 + s, 0], atol=1e-9)


def test_global_matrices_are_parent_times_local_for_each_level():
    rng = np.random.default_rng(3)
    skeleton = chain(5)
    local = rng.normal(size=(2, 5, 4, 4))
    out = global_matrices(skeleton, local)
    for n in range(2):
        expected = local[n, 0]
        for j in range(1, 5):
            expected = expected @ local[n, j]
            np.testing.assert_allclose(out[n, j], expected, rtol=1e-9, atol=1e-9)


def test_parents_first_order_and_bad_skeletons():
    order = parents_first_order([2, -1, 1, 1])
    assert order.tolist() == [1, 2, 3, 0]
    with pytest.raises(ValueError, match="cycle"):
        parents_first_order([1, 0])
    with pytest.raises(AssetError, match="not after its parent"):
        SkeletonData(("a", "b"), [1, -1], [[0] * 3] * 2, [[0, 0, 0, 1]] * 2, [[1] * 3] * 2, [], [])
    with pytest.raises(AssetError, match="unique"):
        SkeletonData(("a", "a"), [-1, 0], [[0] * 3] * 2, [[0, 0, 0, 1]] * 2, [[1] * 3] * 2, [], [])
    with pytest.raises(AssetError, match="skin joint"):
        SkeletonData(("a",), [-1], [[0] * 3], [[0, 0, 0, 1]], [[1] * 3], [4], [np.eye(4)])


def test_clips_refuse_a_node_animated_twice_and_are_found_by_name_or_index():
    track = Track([0.0, 1.0], [[0, 0, 0], [1, 0, 0]])
    with pytest.raises(ValueError, match="twice"):
        AnimationClip("x", [Channel(0, "translation", track), Channel(0, "translation", track)])
    with pytest.raises(ValueError, match="path"):
        Channel(0, "weights", track)
    clips = [bend_clip(), lift_clip()]
    assert (
        find_clip(clips, "lift") == 1 and find_clip(clips, -1) == 1 and find_clip(clips, "0") == 0
    )
    with pytest.raises(KeyError, match="bend"):
        find_clip(clips, "walk")
    with pytest.raises(KeyError, match="there are 2"):
        find_clip(clips, 5)


def test_non_unit_key_quaternions_are_normalised():
    channel = Channel(1, "rotation", Track([0.0, 1.0], [[0, 0, 0, 2.0], [0, 0, 3.0, 3.0]]))
    np.testing.assert_allclose(np.linalg.norm(channel.track.values, axis=-1), 1.0)


@pytest.mark.parametrize(
    ("loop", "time", "expected"),
    [
        (True, 0.5, 0.5),  # between keys
        (True, 2.0, 0.0),  # at the end: wraps to the start
        (True, 2.5, 0.5),  # past the end
        (False, 2.5, 2.0),  # clamped at the last key
        (False, -1.0, 0.0),  # clamped at the first
    ],
)
def test_the_animator_folds_time_into_the_clip(loop, time, expected):
    animator = Animator([lift_clip()], loop=loop)
    assert animator.local_time(0, time) == pytest.approx(expected)


def test_looping_and_clamping_through_the_system():
    skeleton = chain()
    for loop, rise in ((True, 0.5), (False, 2.0)):
        world = make_world()
        character = Skeleton(skeleton)
        world.create_entity(character, Animator([lift_clip()], loop=loop))
        tick(world, AnimationSystem(), dt=0.25, steps=10)  # 2.5 s into a 2 s clip
        assert character.node_position("j0")[1] == pytest.approx(rise)


def test_paused_animators_hold_and_speed_scales_time():
    world = make_world()
    paused, fast = Skeleton(chain()), Skeleton(chain())
    world.create_entity(paused, Animator([lift_clip()], playing=False))
    world.create_entity(fast, Animator([lift_clip()], speed=2.0))
    tick(world, AnimationSystem(), dt=0.25, steps=2)
    assert paused.node_position("j0")[1] == pytest.approx(0.0)
    assert fast.node_position("j0")[1] == pytest.approx(1.0)


def test_cross_fade_weights_rise_linearly_and_the_pose_blends():
    animator = Animator([lift_clip(), bend_clip()])
    animator.play("bend", fade=0.5)
    assert animator.fade_from == 0 and animator.weight == 0.0
    weights = []
    for _ in range(4):
        animator.advance(0.125)
        weights.append(animator.weight)
    assert weights == pytest.approx([0.25, 0.5, 0.75, 1.0])
    assert animator.fade_from is None  # the fade is over
    # Mid-fade, the root's height is the faded-out clip's, scaled by its share.
    world = make_world()
    character = Skeleton(chain())
    fading = Animator([lift_clip(), bend_clip()], time=1.0)
    fading.play("bend", fade=1.0)
    world.create_entity(character, fading)
    tick(world, AnimationSystem(), dt=0.25, steps=1)
    # lift is at t = 1.25 (height 1.25), bend leaves the root at 0; weight 0.25 on bend.
    assert character.node_position("j0")[1] == pytest.approx(1.25 * 0.75)
    playing_since = fading.time
    fading.play("bend")  # already playing: no restart
    assert fading.index == 1 and fading.time == playing_since


def test_group_posing_equals_posing_each_character_alone():
    skeleton = chain(4)
    clips = [bend_clip(), lift_clip(), bend_clip("slow", 30.0, 3.0)]
    rng = np.random.default_rng(7)
    specs = [(i % 3, float(rng.uniform(0, 3)), 0.5 + i / 10, i % 4 == 0) for i in range(12)]

    def animator(spec) -> Animator:
        clip, time, speed, fades = spec
        made = Animator(clips, clip=clip, time=time, speed=speed)
        if fades:
            made.play((clip + 1) % 3, fade=0.6)
        return made

    together = make_world()
    members = [Skeleton(skeleton) for _ in specs]
    for member, spec in zip(members, specs, strict=True):
        together.create_entity(member, animator(spec))
    loose = Skeleton(skeleton)  # no Animator: posed from its own local arrays
    loose.rotations[1] = quat_z(45)
    together.create_entity(loose)
    tick(together, AnimationSystem(), dt=0.1, steps=3)
    for member, spec in zip(members, specs, strict=True):
        alone, single = make_world(), Skeleton(skeleton)
        alone.create_entity(single, animator(spec))
        tick(alone, AnimationSystem(), dt=0.1, steps=3)
        np.testing.assert_allclose(single.palette, member.palette, atol=1e-12)
    assert not np.allclose(members[0].palette, members[1].palette)  # they differ at all
    np.testing.assert_allclose(loose.world[2, :3, 3], [-math.sqrt(0.5), 1 + math.sqrt(0.5), 0])


def test_the_skinned_section_holds_posed_characters_in_one_batch():
    world = make_world()
    model = bar_model()
    for i in range(3):
        world.create_entity(
            Transform(position=(i * 2.0, 0, -10)),
            MeshRenderer(model),
            Skeleton(model.skeleton),
            Animator(model.animations, time=0.25 * i),
        )
    world.create_entity(Transform(position=(0, 0, -12)), MeshRenderer(model))  # unposed
    world.create_entity(DirectionalLight(direction=(-0.3, -1.0, -0.2)))
    tick(world, AnimationSystem(), steps=1)
    queue = extract(world)
    (batch,) = queue.skinned
    assert batch.instance_count == 3 and batch.palettes.shape == (3, 3, 3, 4)
    assert [b.instance_count for b in queue.batches] == [1]  # only the unposed one
    skeletons = [s for _, s in world.get_component(Skeleton)]
    np.testing.assert_allclose(batch.palettes[1], skeletons[1].palette[:, :3], atol=1e-6)
    casters = [c for cascade in queue.shadows.cascades for c in cascade.movers]
    assert any(c.palettes is not None for c in casters)
    assert batch.id in queue.live_batch_ids


def test_skinned_batches_keep_their_id_and_bump_their_version_when_posed():
    from engine.extraction import default_extraction

    world, schedule, model = make_world(), default_extraction(), bar_model()
    world.create_entity(
        Transform(position=(0, 0, -8)),
        MeshRenderer(model),
        Skeleton(model.skeleton),
        Animator(model.animations),
    )
    first = extract(world, schedule).skinned[0]
    version = first.version
    assert extract(world, schedule).skinned[0].version == version  # nothing moved
    tick(world, AnimationSystem(), steps=1)
    again = extract(world, schedule).skinned[0]
    assert again.id == first.id and again.version == version + 1


def test_a_skeleton_of_another_model_is_refused_by_name():
    world = make_world()
    model, other = bar_model(), bar_model()
    world.create_entity(Transform(), MeshRenderer(model), Skeleton(other.skeleton))
    from engine.extraction import ExtractionSchedule
    from engine.systems.skinned import SkinnedSystem

    with pytest.raises(ValueError, match="Skeleton is not its model's"):
        extract(world, ExtractionSchedule([SkinnedSystem()]))
    with pytest.raises(TypeError, match="SkeletonData"):
        Skeleton(model)
    with pytest.raises(ValueError, match="at least one clip"):
        Animator([])


def test_water_reflects_the_characters_above_it():
    from engine.components import Camera, WaterSurface
    from engine.resources import ActiveCamera
    from engine.systems.transform import TransformSystem

    world, model = make_world(), bar_model()
    world.create_entity(
        Transform(position=(0, 0, -20)),
        MeshRenderer(model),
        Skeleton(model.skeleton),
        Animator(model.animations),
    )
    world.create_entity(WaterSurface(size=10.0, height=-0.5, centre=(0.0, -15.0)))
    world.create_entity(DirectionalLight(direction=(-0.3, -1.0, -0.2)))
    camera = world.create_entity(Transform(position=(0, 3, 0)), Camera())
    world.resource(ActiveCamera).entity = camera
    tick(world, TransformSystem())
    queue = extract(world)
    (level,) = queue.water.levels
    (mirrored,) = level.reflection.skinned
    assert mirrored.palettes is not None and mirrored.id in queue.live_batch_ids
    assert level.reflection.batches == []  # nothing static to reflect


def test_a_crowd_is_split_into_batches_a_palette_texture_can_hold(monkeypatch):
    import engine.systems.skinned as skinned

    monkeypatch.setattr(skinned, "MAX_INSTANCES", 4)
    world, model = make_world(), bar_model()
    for i in range(10):
        world.create_entity(
            Transform(position=(i * 0.5, 0, -10)), MeshRenderer(model), Skeleton(model.skeleton)
        )
    queue = extract(world)
    assert sorted(b.instance_count for b in queue.skinned) == [2, 4, 4]


def test_a_paused_character_is_not_posed_again_until_its_time_changes():
    world = make_world()
    character = Skeleton(chain())
    animator = Animator([lift_clip()], time=1.0, playing=False)
    world.create_entity(character, animator)
    tick(world, AnimationSystem(), steps=1)
    posed = character.version
    assert character.node_position("j0")[1] == pytest.approx(1.0)
    tick(world, AnimationSystem(), steps=3)
    assert character.version == posed  # held: its batch is not uploaded again
    animator.time = 1.5  # scrubbed while paused
    tick(world, AnimationSystem(), steps=1)
    assert character.version == posed + 1
    assert character.node_position("j0")[1] == pytest.approx(1.5)


def test_an_animator_without_a_skeleton_warns_once_naming_the_fix(caplog):
    world = make_world()
    data = chain()
    lonely = world.create_entity(Transform(), Animator([bend_clip()]))
    world.create_entity(Transform(), Skeleton(data))  # posed by a script: no warning
    system = AnimationSystem()
    with caplog.at_level("WARNING", logger="engine"):
        tick(world, system, steps=3)
    (record,) = [r for r in caplog.records if "no Skeleton" in r.getMessage()]
    assert f"({lonely})" in record.getMessage() and "Skeleton(model.skeleton)" in record.message
    caplog.clear()
    world.add_component(lonely, Skeleton(data))  # mended: it animates, and says nothing
    with caplog.at_level("WARNING", logger="engine"):
        tick(world, system, steps=2)
    assert not caplog.records
    assert world.component(lonely, Skeleton).posed is not None


def test_models_meshes_skeletons_and_animators_print_in_a_line():
    """``print(model)`` or ``print(animator)`` names what it is, not every array in it."""
    from engine.assets.mesh import ImageData

    texture = ImageData(np.zeros((64, 32, 4), np.uint8), source="bark.png")
    part = ModelPart(box(1, 1, 1), Material(name="bark", texture=texture))
    model = Model([part], source="crate.obj", skeleton=chain(), animations=[bend_clip()])
    assert repr(texture) == "ImageData(32x64, source='bark.png')"
    assert repr(part.mesh) == "MeshData('box', 24 vertices, 12 triangles)"
    assert repr(model) == (
        "Model('crate.obj', 1 part, 12 triangles, skeleton of 3 nodes, animations ['bend'])"
    )
    assert repr(Skeleton(chain())) == (
        "Skeleton(SkeletonData('<generated>', 3 nodes, 3 joints), version=0)"
    )
    animator = Animator(model.animations, "bend", time=0.25)
    assert repr(animator) == (
        "Animator('bend' of ['bend'], time=0.250, speed=1.0, loop=True, playing=True)"
    )
    assert repr(bend_clip()) == "AnimationClip('bend', 1.000 s, 2 channels)"
    assert len(repr(part)) < 120 and len(repr(part.material)) < 600
