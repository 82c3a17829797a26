"""Property-based fuzzing of the loaders: hypothesis profiles, per-case guards, mutations.

Each fuzz test takes a small valid file made in code, mutates it (truncates, flips and
inserts bytes, writes odd 32-bit values, edits JSON values, drops lines, XML elements and
fields; or sets numbers to what they mean something else at: 0, 1, -1, huge, NaN), loads
the result and asserts that it either loads into a valid result or raises AssetError (the
semantic cases also use what loaded: lay a font out and show it, pose and bound a model).
Anything else, a case running past CASE_SECONDS or allocating past CASE_MEMORY, fails the
test, and hypothesis shrinks it to a small reproducer.

Profiles: "default" (50 cases per test, the same ones every run: ``make test``)
and "fuzz" (``make fuzz``: random cases, NATURA_FUZZ_EXAMPLES of them per test, 2000 by
default), picked by the NATURA_FUZZ environment variable. Loads run under tighter asset
limits (FUZZ_LIMITS) so that the memory bound is meaningful.
"""

from __future__ import annotations

import copy
import json
import os
import re
import resource
import signal
import xml.etree.ElementTree as ET
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import Any, TypeVar

from hypothesis import HealthCheck, event, settings
from hypothesis import strategies as st

from engine.assets.limits import asset_limits
from engine.errors import AssetError

T = TypeVar("T")
CASE_SECONDS = 20
CASE_MEMORY = 768 * 2**20
FUZZ_LIMITS = {"max_elements": 2 * 10**6, "max_image_side": 4096, "max_image_pixels": 2**22}
_QUIET = [HealthCheck.too_slow, HealthCheck.function_scoped_fixture, HealthCheck.data_too_large]

settings.register_profile(
    "default",
    max_examples=50,
    deadline=None,
    derandomize=True,
    database=None,
    suppress_health_check=_QUIET,
)
settings.register_profile(
    "fuzz",
    max_examples=int(os.environ.get("NATURA_FUZZ_EXAMPLES", "2000")),
    deadline=5000,
    derandomize=False,  # "default" above is derandomized, and profiles inherit from it
    database=None,
    suppress_health_check=_QUIET,
    print_blob=True,
)
FUZZ = settings.get_profile(os.environ.get("NATURA_FUZZ", "default"))


class CaseTimeout(Exception):
    """A fuzz case ran past CASE_SECONDS: a hang, as far as the test is concerned."""


@contextmanager
def bounded(seconds: int = CASE_SECONDS, memory: int = CASE_MEMORY) -> Iterator[None]:
    """Run a block with an alarm after ``seconds`` and (Linux) at most ``memory`` more bytes
    of address space than the process has now, so a hang or a huge allocation fails the case
    (as CaseTimeout or MemoryError) instead of stalling or swapping the machine."""

    def expire(*_: object) -> None:
        raise CaseTimeout(f"the case ran past {seconds} s")

    previous_handler = signal.signal(signal.SIGALRM, expire)
    soft, hard = resource.getrlimit(resource.RLIMIT_AS)
    signal.alarm(seconds)
    try:
        used = _address_space()
        if used:
            cap = used + memory if hard == resource.RLIM_INFINITY else min(used + memory, hard)
            resource.setrlimit(resource.RLIMIT_AS, (cap, hard))
        with asset_limits(**FUZZ_LIMITS):
            yield
    finally:
        resource.setrlimit(resource.RLIMIT_AS, (soft, hard))
        signal.alarm(0)
        signal.signal(signal.SIGALRM, previous_handler)


def _address_space() -> int:
    """This process's virtual size in bytes (0 where /proc does not say)."""
    try:
        with open("/proc/self/status") as status:
            for line in status:
                if line.startswith("VmSize:"):
                    return int(line.split()[1]) * 1024
    except OSError:
        pass
    return 0


def outcome(load: Callable[[], T], validate: Callable[[T], None]) -> None:
    """Load under the guards; an AssetError is a fine outcome, a result must validate, and
    anything else propagates for hypothesis to shrink. Outcomes show in the statistics."""
    with bounded():
        try:
            result = load()
        except AssetError as exc:
            assert str(exc), "an AssetError must say what is wrong"
            event("refused")
            return
    validate(result)
    event("loaded")


# -- mutations ----------------------------------------------------------------------------------

INTERESTING = [0, 1, 2, 3, 4, 7, 8, 255, 256, 65535, 65536, 2**31 - 1, 2**31, 2**32 - 1, -1]
INTERESTING += [-(2**31), 10**9, 10**15]
_NUMBER = re.compile(rb"-?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?")
_ODD_TOKENS = [b"0", b"-1", b"1e308", b"-1e308", b"nan", b"inf", b"99999999999", b"", b"/"]
_ODD_TOKENS += [b"1/2/3/4", b"//", b"0.5", b"-2147483648", b"4294967296", b"x"]


@st.composite
def mutated_bytes(draw: st.DrawFn, seed: bytes, rounds: int = 4) -> bytes:
    """``seed`` after 1..``rounds`` byte-level edits: flips, truncation, insertions,
    deletions, duplicated spans and odd little-endian 32-bit values."""
    data = bytearray(seed)
    for _ in range(draw(st.integers(1, rounds))):
        if not data:
            break
        at = draw(st.integers(0, len(data) - 1))
        kind = draw(st.sampled_from(["flip", "truncate", "insert", "delete", "dup", "u32"]))
        if kind == "flip":
            data[at] ^= draw(st.integers(1, 255))
        elif kind == "truncate":
            del data[at:]
        elif kind == "insert":
            data[at:at] = draw(st.binary(min_size=1, max_size=8))
        elif kind == "delete":
            del data[at : at + draw(st.integers(1, 16))]
        elif kind == "dup":
            data[at:at] = data[at : at + draw(st.integers(1, 64))]
        else:
            value = draw(st.sampled_from(INTERESTING)) & 0xFFFFFFFF
            data[at : at + 4] = value.to_bytes(4, "little")
    return bytes(data)


@st.composite
def mutated_text(draw: st.DrawFn, seed: str, rounds: int = 4) -> bytes:
    """A text file after token edits (a number replaced by an odd token), dropped and
    duplicated lines, and now and then byte-level edits on top."""
    lines = seed.encode().split(b"\n")
    for _ in range(draw(st.integers(1, rounds))):
        if not lines:
            break
        at = draw(st.integers(0, len(lines) - 1))
        kind = draw(st.sampled_from(["token", "token", "drop", "dup"]))
        if kind == "drop":
            del lines[at]
        elif kind == "dup":
            lines.insert(draw(st.integers(0, len(lines))), lines[at])
        else:
            lines[at] = _swap_number(draw, lines[at])
    data = b"\n".join(lines)
    if draw(st.integers(0, 3)) == 0:
        data = draw(mutated_bytes(data, rounds=2)) if data else data
    return data


# The values a number in a file means something different at, rather than odd bytes: what
# byte and count mutations did not reach (a BMFont's legal size=0 divided the viewer by zero).
SEMANTIC = [b"0", b"1", b"-1", b"1000000000", b"nan"]


@st.composite
def semantic_text(draw: st.DrawFn, seed: str, rounds: int = 3) -> bytes:
    """A text file with 1..``rounds`` of its numbers set to 0, 1, -1, huge or NaN (font
    sizes, line heights, scales and page counts; OBJ indices; COLLADA counts and strides)."""
    data = seed.encode()
    for _ in range(draw(st.integers(1, rounds))):
        numbers = list(_NUMBER.finditer(data))
        if not numbers:
            break
        match = draw(st.sampled_from(numbers))
        data = data[: match.start()] + draw(st.sampled_from(SEMANTIC)) + data[match.end() :]
    return data


def _swap_number(draw: st.DrawFn, line: bytes) -> bytes:
    numbers = list(_NUMBER.finditer(line))
    if not numbers:
        return line
    match = draw(st.sampled_from(numbers))
    if draw(st.booleans()):
        token = draw(st.sampled_from(_ODD_TOKENS))
    else:  # off by one, the most productive edit of a count or an index
        try:
            token = str(int(match.group()) + draw(st.sampled_from([-1, 1]))).encode()
        except ValueError:
            token = b"-" + match.group()
    return line[: match.start()] + token + line[match.end() :]


def _paths(value: Any, prefix: tuple = ()) -> list[tuple]:
    """Every key path into a JSON value (containers and leaves), the root excluded."""
    found = []
    if isinstance(value, dict):
        items = value.items()
    elif isinstance(value, list):
        items = enumerate(value)
    else:
        return found
    for key, child in items:
        found.append((*prefix, key))
        found += _paths(child, (*prefix, key))
    return found


_JSON_VALUES = st.one_of(
    st.sampled_from(INTERESTING),
    st.sampled_from([0.5, -0.0, 1e308, -1e308, 1e-300, 3.4e38]),
    st.sampled_from(["", "x", "data:", "VEC3", "SCALAR", "MAT4", "LINEAR", "CUBICSPLINE"]),
    st.none(),
    st.booleans(),
    st.just([]),
    st.just({}),
    st.lists(st.integers(-1, 4), max_size=4),
)


@st.composite
def mutated_json(draw: st.DrawFn, seed: dict, rounds: int = 3) -> dict:
    """A copy of a JSON document with 1..``rounds`` edits: a value replaced (odd values, or
    an integer off by one), a field or list entry dropped, a list entry duplicated."""
    doc = copy.deepcopy(seed)
    for _ in range(draw(st.integers(1, rounds))):
        paths = _paths(doc)
        if not paths:
            break
        *parents, key = draw(st.sampled_from(paths))
        holder = doc
        for step in parents:
            holder = holder[step]
        kind = draw(st.sampled_from(["replace", "replace", "nudge", "drop", "dup"]))
        old = holder[key]
        if kind == "drop":
            del holder[key]
        elif kind == "dup" and isinstance(holder, list):
            holder.insert(key, copy.deepcopy(old))
        elif kind == "nudge" and isinstance(old, int) and not isinstance(old, bool):
            holder[key] = old + draw(st.sampled_from([-1, 1, 4, 2**20]))
        else:
            holder[key] = draw(_JSON_VALUES)
    return doc


@st.composite
def mutated_xml(draw: st.DrawFn, seed: str, rounds: int = 3) -> bytes:
    """An XML document after 1..``rounds`` structural edits (an element dropped or repeated,
    an attribute dropped or given an odd value), then sometimes text edits on top."""
    root = ET.fromstring(seed)
    for _ in range(draw(st.integers(1, rounds))):
        pairs = [(parent, child) for parent in root.iter() for child in parent]
        if not pairs:
            break
        parent, child = draw(st.sampled_from(pairs))
        kind = draw(st.sampled_from(["drop", "dup", "attribute", "attribute"]))
        if kind == "drop":
            parent.remove(child)
        elif kind == "dup":
            parent.insert(list(parent).index(child), copy.deepcopy(child))
        elif child.attrib:
            name = draw(st.sampled_from(sorted(child.attrib)))
            if draw(st.booleans()):
                del child.attrib[name]
            else:
                child.attrib[name] = draw(st.sampled_from(_ODD_TOKENS)).decode() or "#x"
    text = ET.tostring(root, encoding="unicode")
    return draw(mutated_text(text, rounds=2)) if draw(st.booleans()) else text.encode()


@st.composite
def semantic_json(draw: st.DrawFn, seed: dict, rounds: int = 3) -> dict:
    """A copy of a JSON document with 1..``rounds`` of its numbers set to 0, 1, -1, huge or
    NaN (glTF counts, strides, byte offsets, indices, sizes)."""
    doc = copy.deepcopy(seed)
    for _ in range(draw(st.integers(1, rounds))):
        numbers = [p for p in _paths(doc) if _number_at(doc, p)]
        if not numbers:
            break
        *parents, key = draw(st.sampled_from(numbers))
        holder = doc
        for step in parents:
            holder = holder[step]
        holder[key] = draw(st.sampled_from([0, 1, -1, 10**9, float("nan")]))
    return doc


def _number_at(doc: Any, path: tuple) -> bool:
    for step in path:
        doc = doc[step]
    return isinstance(doc, int | float) and not isinstance(doc, bool)


def json_bytes(doc: dict) -> bytes:
    """JSON as a glTF writer would write it (NaN and Infinity are what json writes for them)."""
    return json.dumps(doc, separators=(",", ":")).encode()
