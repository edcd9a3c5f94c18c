"""The sonar models (pure numpy): configuration, cone layout, the rules of "rules" and "webots".

Four modes share SonarConfig and the scan() of core/sonar/analytic.py and
sim/sonar.py:
- "realistic": the calibrated acoustic model (core/sonar/acoustic.py,
  fan.py, multipath.py, returns.py, realistic.py; docs/sonar.md): echo
  amplitudes from the transducer's beam, spreading, air absorption and the
  surfaces, specular bounces up to `multipath`, the first return above the
  threshold by time of flight;
- "rules": the first-hit incidence rules below (the "realistic" sonar before
  the acoustic model), on the cone of rays laid out here;
- "webots": Webots' documented DistanceSensor "sonar" rule on the same cone:
  a ray whose incidence exceeds pi/8 is lost (it reports the sensor's range),
  the sensor returns the nearest ray; no surfaces, noise, dropout or blanking;
- "ideal": the paper's training-data sonar: the shortest distance within each
  sector in the horizontal plane, sampled by a dense level fan whose rays
  include both edges of every sector.

The cone: a ping once (or `pings_per_sector` times) per 15 deg sector from
the reference (goal) direction, sampled by `rays_h` x `rays_v` rays; a
simulator (sim/sonar.py) or the analytic caster (core/sonar/analytic.py)
finds where each ray first meets something and hands back RayHits;
`reduce_hits` decides which rays echo and keeps, per ping, the nearest echo
(first echo) and, per sector, the shortest ping.

The rules of "rules", each with an off switch in SonarConfig:
- smooth surfaces reflect like a mirror: a ray echoes only if its incidence
  (angle to the surface normal) is at most the critical angle (22.5 deg, the
  rule Webots uses) and, with `specular_receive`, so is the incidence measured
  from the ping's axis: the transducer listens along its axis, so a mirror
  patch must face the axis too (two-way rule). Without it a cone's edge ray
  would rescue an oblique wall (a wall at 30 deg has rays at 17.5 deg inside a
  12.5 deg cone); with it a smooth plane vanishes once the ping meets it more
  than 22.5 deg off its normal, whatever the cone, and it is seen over a
  narrower sweep than a corrugated one.
- corrugated surfaces scatter: a ray echoes with probability
  cos(incidence)**corrugated_exponent up to `corrugated_max_incidence` (near
  grazing), so any part of the object inside the beam can answer, which is why
  corrugated objects look wider than they are (paper, section 6).
- blanking (`min_range`), `max_range`, range noise (`noise_rel` * r +
  `noise_abs`, Gaussian), missing echoes (`dropout` per ping); "realistic"
  uses the same three.
The floor counts as smooth (hits on it are flagged smooth by the adapter).
"""
from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from typing import NamedTuple, cast

import numpy as np
import numpy.typing as npt

from bulletnav.core.arrays import BoolArray, FloatArray, IntArray
from bulletnav.core.interfaces import N_SECTORS, SECTOR_WIDTH, SonarRays
from bulletnav.core.sonar.acoustic import AcousticParams

MODES = ("realistic", "rules", "webots", "ideal")
CONE_MODES = ("rules", "webots")  # the modes laid out as cones of rays
MAX_MULTIPATH = 4  # specular bounces the acoustic model traces at most
WEBOTS_LOST = math.pi / 8  # [rad] Webots DistanceSensor "sonar": rays beyond this incidence are lost


@dataclass(frozen=True)
class SonarConfig:
    half_angle: float = math.radians(12.5)  # [rad] horizontal half-angle of a ping's cone (Polaroid 6500 class)
    vertical_half_angle: float = math.radians(12.5)  # [rad] vertical half-angle (0: level rays only)
    rays_h: int = 5  # rays across the cone horizontally (1: the axis only)
    rays_v: int = 3  # rays across the cone vertically (1: level only)
    pings_per_sector: int = 1  # ping axes evenly spaced inside each 15 deg sector
    min_range: float = 0.15  # [m] blanking: echoes nearer than this are not heard (0: off)
    max_range: float = 3.0  # [m] listening time; beyond it no echo
    smooth_critical_angle: float = math.radians(22.5)  # [rad] smooth: no echo above this incidence (pi/2: off)
    specular_receive: bool = True  # smooth: incidence from the ping axis must pass too (False: per ray only)
    corrugated_max_incidence: float = math.radians(85.0)  # [rad] corrugated: no echo beyond (near grazing)
    corrugated_exponent: float = 1.0  # echo probability cos(incidence)**this (0: always echoes)
    noise_rel: float = 0.01  # range noise sigma proportional to range (0: off)
    noise_abs: float = 0.005  # [m] constant part of the range noise sigma (0: off)
    dropout: float = 0.02  # probability that a ping's echo goes missing (0: off)
    speed_of_sound: float = 343.0  # [m/s] for ping timing
    ideal_rays_per_sector: int = 60  # level rays per sector in mode "ideal" (spacing 0.25 deg)
    multipath: int = 2  # specular bounces the acoustic model traces (0: first hits only)
    acoustic: AcousticParams = AcousticParams()  # the calibrated acoustic model (mode "realistic")

    def __post_init__(self) -> None:
        angles = (self.half_angle, self.vertical_half_angle, self.smooth_critical_angle,
                  self.corrugated_max_incidence)
        if not all(math.isfinite(a) and 0.0 <= a <= math.pi / 2 for a in angles):
            raise ValueError(f"sonar angles must lie in [0, 90] deg: {angles}")
        if min(self.rays_h, self.rays_v, self.pings_per_sector, self.ideal_rays_per_sector) < 1:
            raise ValueError("sonar ray and ping counts must be >= 1")
        if not (0.0 <= self.min_range < self.max_range < math.inf):
            raise ValueError(f"sonar needs 0 <= min_range < max_range < inf: {self.min_range}, {self.max_range}")
        if min(self.noise_rel, self.noise_abs, self.corrugated_exponent) < 0 or not 0 <= self.dropout <= 1:
            raise ValueError("sonar noise and exponent must be >= 0, dropout in [0, 1]")
        if not self.speed_of_sound > 0:
            raise ValueError(f"speed_of_sound must be > 0: {self.speed_of_sound}")
        if not 0 <= self.multipath <= MAX_MULTIPATH:
            raise ValueError(f"multipath must lie in [0, {MAX_MULTIPATH}]: {self.multipath}")

    @property
    def ping_period(self) -> float:
        """[s] one ping listens for the round trip to max_range (3 m: 17.5 ms)."""
        return 2.0 * self.max_range / self.speed_of_sound


class RayHits(NamedTuple):
    """What the simulator adapter hands the model: each ray's first hit."""
    hit: BoolArray  # (N,) bool: the ray met something within max_range
    distance: FloatArray  # (N,) [m] from the ray origin; inf on a miss
    normal: FloatArray  # (N, 3) unit surface normal at the hit (0 on a miss)
    smooth: BoolArray  # (N,) bool: the surface hit is smooth (the floor counts as smooth)


class RayLayout(NamedTuple):
    """The rays of one scan (world frame) and which ping and sector each belongs to."""
    origins: FloatArray  # (N, 3) [m]
    dirs: FloatArray  # (N, 3) unit
    ends: FloatArray  # (N, 3) [m] origin + max_range * dir
    ping: IntArray  # (N,) int ping index 0..P-1 (ideal: one "ping" per ray)
    sector: IntArray  # (N,) int sector 0..23 of the ray's ping
    axis: FloatArray  # (N,) [rad] world azimuth of the ray's ping axis
    mode: str


class SonarScan(NamedTuple):
    ranges: FloatArray  # (24,) [m] shortest echo per sector from the goal direction; inf = no echo
    rays: SonarRays | None  # the rays of the scan, for records and recordings
    ghost: BoolArray | None = None  # (24,) the sector's range came over a mirror (acoustic model only)
    level: FloatArray | None = None  # (24,) [dB] loudest echo envelope per sector (acoustic model only)


def _directions(azimuth: FloatArray, elevation: FloatArray) -> FloatArray:
    ce = np.cos(elevation)
    return np.column_stack([ce * np.cos(azimuth), ce * np.sin(azimuth), np.sin(elevation)])


def _positions(position: npt.ArrayLike, sector_of_ray: IntArray) -> FloatArray:
    """Ray origins from one position (3,) or one per sector (24, 3) (robot moving during a scan)."""
    pos = np.asarray(position, float)
    if pos.shape == (3,):
        return np.broadcast_to(pos, (len(sector_of_ray), 3)).copy()
    if pos.shape != (N_SECTORS, 3):
        raise ValueError(f"sonar position must be (3,) or ({N_SECTORS}, 3), got {pos.shape}")
    return pos[sector_of_ray]


@functools.lru_cache(maxsize=16)
def _cone(config: SonarConfig) -> tuple[FloatArray, IntArray, FloatArray, FloatArray]:
    """Per ray of a realistic scan: azimuth offset from its ping axis, ping index, the
    axis relative to ref_angle, and elevation [rad] (read-only arrays, cached per config)."""
    m = config.pings_per_sector
    # cast: numpy's stubs type an int array times a float as floating[Any]; it is float64
    axes = cast("FloatArray", (np.arange(N_SECTORS * m) + 0.5) * (SECTOR_WIDTH / m))
    du = np.linspace(-1.0, 1.0, config.rays_h) * config.half_angle if config.rays_h > 1 else np.zeros(1)
    dv = np.linspace(-1.0, 1.0, config.rays_v) * config.vertical_half_angle if config.rays_v > 1 \
        else np.zeros(1)
    uu, vv = (g.ravel() for g in np.meshgrid(du, dv, indexing="ij"))
    ping = np.repeat(np.arange(len(axes)), len(uu))
    out = (np.tile(uu, len(axes)), ping, axes[ping], np.tile(vv, len(axes)))
    for a in out:
        a.flags.writeable = False
    return out


def layout_rays(config: SonarConfig, position: npt.ArrayLike, ref_angle: float, mode: str = "rules") -> RayLayout:
    """Rays of one scan of a cone mode or "ideal" from `position` (3,) [m] (or one per sector,
    (24, 3)), ref_angle [rad]. The acoustic model lays out a fan (core/sonar/fan.py)."""
    if mode not in CONE_MODES + ("ideal",):
        raise ValueError(f"layout_rays lays out the modes {CONE_MODES + ('ideal',)}: {mode!r}")
    if mode == "ideal":
        n = config.ideal_rays_per_sector
        azimuth = cast("FloatArray", ref_angle + np.arange(N_SECTORS * n) * (SECTOR_WIDTH / n))  # as _cone
        ping, elevation, axis = np.arange(N_SECTORS * n), np.zeros(N_SECTORS * n), azimuth
        sector = ping // n
    else:
        offsets, ping, axis0, elevation = _cone(config)
        axis = ref_angle + axis0
        azimuth, sector = axis + offsets, ping // config.pings_per_sector
    dirs = _directions(azimuth, elevation)
    origins = _positions(position, sector)
    return RayLayout(origins, dirs, origins + config.max_range * dirs, ping, sector, axis, mode)
