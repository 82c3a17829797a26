"""Weather: clear, cloudy, rain or snow, and the blended values the systems read.

One resource holds what the sky is doing. ``set`` starts a transition from whatever shows
now (a transition cut short by another starts from where it had got to, so nothing jumps)
to a state's targets, eased over ``seconds``; ``step`` (the WeatherSystem calls it every
fixed step) moves it on. The systems read only the blended fields: ``cloudiness``,
``rain``, ``snowfall`` (and their sum ``precipitation``), ``fog_boost``, ``light_dim`` and
``wind_strength``, which follow the transition, and ``wetness`` and ``snow_cover``, which
lag behind the weather as ground does: wet ground rises while it rains and dries after,
snow settles while it snows and melts after. Pure Python; no GL.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields

# Seconds for the ground to follow the weather: to soak, to dry, to settle snow, to melt it.
WET_SECONDS = 12.0
DRY_SECONDS = 60.0
SETTLE_SECONDS = 40.0
MELT_SECONDS = 120.0


@dataclass(frozen=True, slots=True)
class WeatherLook:
    """What one weather state looks like once a transition to it has finished.

    ``cloudiness`` 0-1 (how much of the sky is overcast), ``rain`` and ``snowfall`` 0-1
    (how hard it falls), ``fog_boost`` (the fog's density times ``1 + fog_boost``),
    ``light_dim`` 0-1 (the share of the sun's direct light the clouds take away) and
    ``wind_strength`` (a multiplier of the wind's strength).
    """

    cloudiness: float
    rain: float
    snowfall: float
    fog_boost: float
    light_dim: float
    wind_strength: float


LOOKS: dict[str, WeatherLook] = {
    "clear": WeatherLook(0.0, 0.0, 0.0, 0.0, 0.0, 1.0),
    "cloudy": WeatherLook(0.65, 0.0, 0.0, 0.5, 0.45, 1.5),
    "rain": WeatherLook(0.95, 1.0, 0.0, 1.4, 0.7, 2.2),
    "snow": WeatherLook(0.85, 0.0, 1.0, 1.8, 0.5, 0.8),
}
STATES: tuple[str, ...] = tuple(LOOKS)
_BLENDED = tuple(f.name for f in fields(WeatherLook))


def _ease(t: float) -> float:
    t = min(max(t, 0.0), 1.0)
    return t * t * (3.0 - 2.0 * t)


def _follow(value: float, target: float, rise: float, fall: float, dt: float) -> float:
    """``value`` moved towards ``target`` by ``dt``, exponentially, ``rise`` or ``fall`` s."""
    seconds = rise if target > value else fall
    return target + (value - target) * math.exp(-dt / seconds)


@dataclass(slots=True)
class Weather:
    """The world's weather (a resource): the state it is heading to and what shows now.

    ``state`` is the target (one of STATES); ``weather.set("rain", seconds=10)`` changes
    it. The blended fields are read-only for the systems; set them through ``set``.
    """

    state: str = "clear"
    cloudiness: float = 0.0
    rain: float = 0.0
    snowfall: float = 0.0
    fog_boost: float = 0.0
    light_dim: float = 0.0
    wind_strength: float = 1.0
    wetness: float = 0.0
    snow_cover: float = 0.0
    duration: float = 0.0
    elapsed: float = 0.0
    _start: WeatherLook = field(default=LOOKS["clear"], repr=False)

    def __post_init__(self) -> None:
        if self.state not in LOOKS:
            raise ValueError(f"weather must be one of {STATES}, got {self.state!r}")
        self._show(LOOKS[self.state], 1.0)
        self._start = LOOKS[self.state]

    @property
    def precipitation(self) -> float:
        """How hard anything falls, 0-1: rain and snow together."""
        return min(self.rain + self.snowfall, 1.0)

    @property
    def progress(self) -> float:
        """How far the transition has got, 0-1 (1: settled on ``state``)."""
        return 1.0 if self.duration <= 0.0 else min(self.elapsed / self.duration, 1.0)

    def set(self, state: str, seconds: float = 10.0) -> None:
        """Head for ``state`` over ``seconds`` (0: at once), from what shows now."""
        if state not in LOOKS:
            raise ValueError(f"weather must be one of {STATES}, got {state!r}")
        if not (math.isfinite(seconds) and seconds >= 0.0):
            raise ValueError(f"weather transition must be >= 0 seconds, got {seconds!r}")
        self._start = self.look()
        self.state = state
        self.duration = float(seconds)
        self.elapsed = 0.0
        if seconds == 0.0:
            self._show(LOOKS[state], 1.0)

    def settle(self) -> None:
        """Finish the transition and bring the ground to the weather's (soaked in rain,
        snowed over in snow, dry otherwise), as if it had gone on for a long time: a
        scene, a screenshot or a test that starts in rain."""
        self.elapsed = self.duration
        self._show(LOOKS[self.state], 1.0)
        self.wetness, self.snow_cover = self.rain, self.snowfall

    def cycle(self, seconds: float = 10.0) -> str:
        """Head for the next state in STATES order (clear after snow); returns its name."""
        following = STATES[(STATES.index(self.state) + 1) % len(STATES)]
        self.set(following, seconds)
        return following

    def look(self) -> WeatherLook:
        """The blended values showing now, as a WeatherLook."""
        return WeatherLook(*(getattr(self, name) for name in _BLENDED))

    def step(self, dt: float) -> None:
        """Move the transition and the ground on by ``dt`` seconds."""
        dt = max(float(dt), 0.0)
        self.elapsed = min(self.elapsed + dt, self.duration)
        self._show(LOOKS[self.state], _ease(self.progress))
        self.wetness = _follow(self.wetness, self.rain, WET_SECONDS, DRY_SECONDS, dt)
        self.snow_cover = _follow(self.snow_cover, self.snowfall, SETTLE_SECONDS, MELT_SECONDS, dt)

    def _show(self, target: WeatherLook, amount: float) -> None:
        for name in _BLENDED:
            start = getattr(self._start, name) if amount < 1.0 else 0.0
            end = getattr(target, name)
            setattr(self, name, start + (end - start) * amount)
