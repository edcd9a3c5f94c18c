"""Echo returns of traced paths (pure numpy + scipy): where each return comes from and how strong.

At hit k of ray j the sound can come back three ways (levels in
core/sonar/acoustic.py):
- diffusely (Lambert-like), back along the path it came (through the same
  mirrors): range = the path length;
- specularly along the same path, when the face mirrors it straight back:
  range = the path length;
- specularly straight back to the transducer from hit k >= 1, when the
  mirrors close the loop (a 90 deg corner sends it back parallel to where it
  left): range = half the loop.
Returns along a path with a mirror in it (k >= 1, the first two ways) come
from an object seen in a mirror, at the longer path's range: ghosts. The
third way is a corner's echo, a real reflector at its apex. Specular lobes
are integrated over each beamlet from its neighbours' angles, so a narrow
lobe cannot fall between two rays (no sampling holes).
"""
from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from bulletnav.core.arrays import BoolArray, FloatArray, IntArray
from bulletnav.core.sonar.acoustic import AcousticParams, vertical_integrals, vertical_tables
from bulletnav.core.sonar.fan import Fan
from bulletnav.core.sonar.multipath import Paths

SAME_FACE = math.cos(math.radians(30.0))  # neighbours whose normals differ less are on one face
PLANE_RATE = 2.0  # d psi / d azimuth on a plane (psi = 2 x incidence), when no neighbour tells


class Entries(NamedTuple):
    """The traced hits that can be heard (hit k of ray j), with their return factors without V."""
    ray: IntArray  # (E,) j
    hit: IntArray  # (E,) k
    e_lo: FloatArray  # (E,) [rad] the floor's edge of the beam at the hit
    e_hi: FloatArray  # (E,) [rad] the lowest top passed on the way (bodies' tops)
    diffuse: FloatArray  # (E,) reciprocal diffuse factor
    specular: FloatArray  # (E,) reciprocal specular factor
    corner: FloatArray  # (E,) straight-back specular factor (0 at k = 0)
    corner_range: FloatArray  # (E,) [m] half the loop of the straight-back return


class Returns(NamedTuple):
    ping: IntArray  # (R,)
    ray: IntArray  # (R,)
    range: FloatArray  # (R,) [m]
    intensity: FloatArray  # (R,) relative to the reference
    ghost: BoolArray  # (R,)


def signed_angle(a: FloatArray, b: FloatArray) -> FloatArray:
    """Angle [rad] from 2D vectors a to b (..., 2), in (-pi, pi]."""
    out: FloatArray = np.arctan2(a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0], np.sum(a * b, axis=-1))
    return out


def _wrap(a: FloatArray) -> FloatArray:
    """Angles into [-pi, pi] (for differences of angles in (-pi, pi])."""
    out: FloatArray = a - (2 * np.pi) * np.rint(a / (2 * np.pi))
    return out


def same_faces(paths: Paths, neighbours: IntArray) -> tuple[BoolArray, BoolArray]:
    """(N, K+1) each: the previous / next ray met the same faces up to and including hit k."""
    out = []
    for side in (0, 1):
        nb = neighbours[:, side]
        at = np.maximum(nb, 0)
        eq = (paths.body[at] == paths.body) & paths.hit[at] & paths.hit & (nb >= 0)[:, None]
        eq &= np.einsum("nkc,nkc->nk", paths.normal[at], paths.normal) > SAME_FACE
        out.append(np.logical_and.accumulate(eq, axis=1))
    return out[0], out[1]


def beamlet_lobe(psi: FloatArray, on_prev: BoolArray, on_next: BoolArray, step: float,
                 sigma: float) -> FloatArray:
    """int over each beamlet (step wide) of exp(-psi^2 / 2 sigma^2) d azimuth; psi (3, E): the
    beamlet's own angle, then its previous and next neighbour's, linear across the beamlet at the
    rate the neighbours on the same faces show (PLANE_RATE if none)."""
    from scipy.special import erf  # here, not at the top: scipy's import slows every command's start
    p0, pp, pn = psi
    g = np.where(on_prev & on_next, _wrap(pn - pp) / (2 * step),
                 np.where(on_prev, _wrap(p0 - pp) / step, np.where(on_next, _wrap(pn - p0) / step, PLANE_RATE)))
    half = np.abs(g) * step / 2
    s = sigma * math.sqrt(2.0)
    wide = half > 1e-9
    spread = sigma * math.sqrt(math.pi / 2) * (erf((p0 + half) / s) - erf((p0 - half) / s)) \
        / np.where(wide, np.abs(g), 1.0)
    out: FloatArray = np.where(wide, spread, step * np.exp(-p0 ** 2 / (2 * sigma ** 2)))
    return out


def _angles(paths: Paths, origins: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Flat over (ray, hit): psi of the reciprocal return (the mirrored ray against the way it came),
    psi of the straight-back one (against the way to the transducer), and the distance back [m]."""
    inc, nrm = paths.incoming.reshape(-1, 2), paths.normal.reshape(-1, 2)
    out = inc - 2.0 * (inc[:, 0] * nrm[:, 0] + inc[:, 1] * nrm[:, 1])[:, None] * nrm
    back = (origins[:, None, :2] - paths.point[..., :2]).reshape(-1, 2)
    dist = np.maximum(np.sqrt(back[:, 0] ** 2 + back[:, 1] ** 2), 1e-9)
    return signed_angle(out, -inc), signed_angle(out, back / dist[:, None]), dist


def entries(params: AcousticParams, paths: Paths, origins: FloatArray, neighbours: IntArray) -> Entries:
    """The return factors of every traced hit the beam reaches (module docstring), worked out on
    the rays that hit something only (a neighbour that hit nothing is on no face)."""
    rows = np.flatnonzero(paths.hit[:, 0])
    local = np.full(len(neighbours), -1, np.intp)
    local[rows] = np.arange(len(rows))
    near = neighbours[rows]
    near = np.where(near >= 0, local[np.maximum(near, 0)], -1)
    # a hit at path length 0 (the transducer on a face: the robot touching it) gives an infinite
    # level and nan factors beside it; the values stay as they were, without numpy's warnings
    with np.errstate(divide="ignore", invalid="ignore"):
        ent = _entries(params, paths.of_rays(rows), origins[rows], near)
    return ent._replace(ray=rows[ent.ray])


def _entries(params: AcousticParams, paths: Paths, origins: FloatArray, neighbours: IntArray) -> Entries:
    k1 = paths.hit.shape[1]
    length = np.where(paths.hit, paths.length, 1.0)
    z0 = origins[:, 2:3]
    e_lo = np.arctan2(-z0, length)
    e_hi = np.minimum.accumulate(np.arctan2(paths.height - z0, length), axis=1)
    f = np.flatnonzero(paths.hit & (e_hi > e_lo))
    j, k = f // k1, f % k1
    share = np.where(paths.smooth, params.smooth_specular, params.corrugated_specular)
    through = np.concatenate([np.ones((len(share), 1)), np.cumprod(share, axis=1)[:, :-1]], axis=1).reshape(-1)[f]
    el, sh = length.reshape(-1)[f], share.reshape(-1)[f]
    loss = 10.0 ** (-params.absorption * 2 * el / 10.0) * through ** 2 / el ** 2
    psi_r, psi_c, dist = _angles(paths, origins)
    inc, nrm = paths.incoming.reshape(-1, 2)[f], paths.normal.reshape(-1, 2)[f]
    cos_i = np.clip(-(inc[:, 0] * nrm[:, 0] + inc[:, 1] * nrm[:, 1]), 0.0, 1.0)
    diffuse = 4 * 10 ** (params.corrugated_strength / 10) * cos_i ** params.corrugated_exponent \
        * params.ray_step * ~paths.smooth.reshape(-1)[f] * loss
    near_p, near_n = (a.reshape(-1)[f] for a in same_faces(paths, neighbours))
    fp, fn = np.maximum(neighbours[j, 0], 0) * k1 + k, np.maximum(neighbours[j, 1], 0) * k1 + k
    psi = np.stack([np.concatenate([a[g] for a in (psi_r, psi_c)]) for g in (f, fp, fn)])
    lobes = beamlet_lobe(psi, np.tile(near_p, 2), np.tile(near_n, 2), params.ray_step, params.smooth_lobe)
    e = len(f)
    specular = 4 * params.lobe_norm * sh * lobes[:e] * loss
    loop = el + dist[f]
    corner = np.where(k >= 1, 4 * params.lobe_norm * through * sh * lobes[e:]
                      * 10.0 ** (-params.absorption * loop / 10.0) / (loop / 2) ** 2, 0.0)
    return Entries(j, k, e_lo.reshape(-1)[f], e_hi.reshape(-1)[f], diffuse, specular, corner, loop / 2)


def pair_returns(params: AcousticParams, speed_of_sound: float, fan: Fan, paths: Paths, ent: Entries,
                 floor: float) -> Returns:
    """Every (ping, hit) return the pings hear: reciprocal ones (ghosts past a mirror), then the
    straight-back ones; entries whose best return stays below `floor` (relative intensity) are left out."""
    diffuse_t, specular_t = vertical_tables(params, speed_of_sound)
    v_max = max(float(diffuse_t[:, -1].max()), float(specular_t[:, -1].max()))
    recip_items = np.flatnonzero((ent.diffuse + ent.specular) * v_max >= floor)
    corner_items = np.flatnonzero(ent.corner * v_max >= floor)
    items = np.concatenate([recip_items, corner_items])
    kind = np.arange(len(items)) >= len(recip_items)
    j = ent.ray[items]
    counts = fan.ray_start[j + 1] - fan.ray_start[j]
    rep = np.repeat(np.arange(len(items)), counts)
    pos = np.arange(len(rep)) - np.repeat(np.cumsum(counts) - counts, counts)
    pair = fan.by_ray[fan.ray_start[j[rep]] + pos]
    e = items[rep]
    row, lo, hi = fan.pair_offset[pair], ent.e_lo[e], ent.e_hi[e]
    v_d, v_s = vertical_integrals((diffuse_t, specular_t), row, lo, hi, params.beam_span)
    corner = kind[rep]
    recip = ent.diffuse[e] * v_d + ent.specular[e] * v_s
    intensity = np.where(corner, ent.corner[e] * v_s, recip)
    rng = np.where(corner, ent.corner_range[e], paths.length[ent.ray[e], ent.hit[e]])
    return Returns(fan.pair_ping[pair], ent.ray[e], rng, intensity, ~corner & (ent.hit[e] >= 1))
