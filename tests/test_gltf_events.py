"""Animation events in glTF: a clip's markers are written to its animation's
``extras.events`` and read back from there; malformed markers are an AssetError naming the
animation and the marker."""

from __future__ import annotations

import base64
import json

import pytest

from engine.assets.gltf import load_gltf
from engine.assets.gltf_accessors import split_glb
from engine.assets.gltf_write import save_glb
from engine.errors import AssetError
from tests.helpers import arm_model


def _with_events(tmp_path, events):
    """The arm model as a .gltf whose first animation's extras.events is ``events``."""
    glb = save_glb(arm_model(), tmp_path / "arm.glb")
    chunk, binary = split_glb(glb.read_bytes(), glb)
    text = json.loads(chunk)
    text["animations"][0]["extras"] = {"events": events}
    text["buffers"][0]["uri"] = (
        "data:application/octet-stream;base64," + base64.b64encode(binary).decode()
    )
    path = tmp_path / "arm.gltf"
    path.write_text(json.dumps(text))
    return path


def test_clip_events_round_trip_through_extras(tmp_path):
    model = arm_model()
    model.animations[0].events = [(0.75, "clap"), (0.25, "stomp")]
    loaded = load_gltf(save_glb(model, tmp_path / "arm.glb"))
    swing = next(c for c in loaded.animations if c.name == "swing")
    assert swing.events == [(0.25, "stomp"), (0.75, "clap")]
    assert next(c for c in loaded.animations if c.name == "mixed").events == []


def test_events_in_hand_written_extras_load(tmp_path):
    loaded = load_gltf(_with_events(tmp_path, [[0.5, "step"], [0, "start"]]))
    assert loaded.animations[0].events == [(0.0, "start"), (0.5, "step")]


@pytest.mark.parametrize(
    "events",
    ["step", [[0.5]], [["0.5", "step"]], [[-1.0, "step"]], [[0.5, 3]], [[True, "x"]], [{"t": 1}]],
)
def test_malformed_events_are_refused_by_name(tmp_path, events):
    with pytest.raises(AssetError, match=r"arm\.gltf: animation 0 extras\.events"):
        load_gltf(_with_events(tmp_path, events))
