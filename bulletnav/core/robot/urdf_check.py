"""Validate a URDF before PyBullet sees it (pure stdlib and numpy).

PyBullet's URDF parser trusts its input: some malformed files crash the whole
process (two root links, for one) and others load as something unintended
(a zero mass makes a link static, a zero axis a joint that never turns).
check_urdf(path, joints) raises UserError with one line naming the file and
the first problem; urdf_problems(text) lists them all. Checked:
  - XML: one <robot>, named links and joints, known joint types, one tree;
  - numbers: finite, the right count, sizes > 0, limits finite, lower <= upper;
  - physics: each <inertial> has a mass in MASS_RANGE and an inertia matrix
    that is positive definite and whose principal moments satisfy the
    triangle inequality (a + b >= c, as every real body's do); each <axis>
    is a unit vector; each wheel (the child link of a continuous joint) has
    collision radii in WHEEL_RADIUS;
  - files: every mesh exists as a regular file of at most 10 MB (PyBullet
    only warns about a missing one, on stdout) that trimesh reads as a mesh
    PyBullet can load (core/robot/urdf_meshes.py: format, binary STL size,
    triangle count, not degenerate), and the joints the caller needs exist
    (the tricycle's five: sim/robot_parts.JOINT_NAMES).
Everything is checked before PyBullet is imported, so a bad file is one line
and never follows PyBullet's build banner.
"""
from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

from bulletnav.core.robot.urdf_meshes import mesh_problem
from bulletnav.errors import UserError
from bulletnav.fileio import check_input_file, read_input_bytes

JOINT_TYPES = ("revolute", "continuous", "prismatic", "fixed", "floating", "planar")
_LIMITED = ("revolute", "prismatic")  # URDF requires <limit lower upper> on these
MASS_RANGE = (0.001, 1000.0)  # [kg] of one link: 1 g to a tonne (the tricycle's are 0.3-11 kg)
WHEEL_RADIUS = (0.01, 1.0)  # [m] collision radius of a wheel
AXIS_TOLERANCE = 1e-3  # |norm - 1| of a joint axis ("0 0.7071 0.7071" is a unit vector)
TRIANGLE_RTOL = 1e-6  # slack of a + b >= c, relative to c (a thin disc has a + b = c exactly)


def check_urdf(path: str | Path, joints: tuple[str, ...] = ()) -> Path:
    """Return the path if the URDF is sound and has `joints`, else raise UserError (one line)."""
    p = Path(path)
    try:
        text = read_input_bytes(p).decode("utf-8")
    except FileNotFoundError:
        raise UserError(f"{p}: URDF file not found") from None
    except OSError as err:
        raise UserError(f"{p}: cannot read URDF: {err.strerror or err}") from None
    except UnicodeDecodeError as err:
        raise UserError(f"{p}: cannot read URDF: {err}") from None
    problems = urdf_problems(text, p.parent, joints)  # the joints the caller needs
    if problems:
        more = f" (and {len(problems) - 1} more)" if len(problems) > 1 else ""
        raise UserError(f"{p}: {problems[0]}{more}")
    return p


def urdf_problems(text: str, folder: Path | None = None, needed: tuple[str, ...] = ()) -> list[str]:
    """Every problem found in URDF text, one short line each (empty = sound); mesh files
    are looked for relative to `folder` (not at all if None), the joints `needed` must exist."""
    try:
        root = ET.fromstring(text)
    except ET.ParseError as err:
        return [f"malformed XML ({err})"]
    if root.tag != "robot":
        return [f"root element is <{root.tag}>, expected <robot>"]
    links = [el.get("name") for el in root.findall("link")]
    joints = root.findall("joint")
    problems = _name_problems("link", links) + _name_problems("joint", [j.get("name") for j in joints])
    if not links:
        return problems + ["no <link> elements"]
    for joint in joints:
        problems += _joint_problems(joint, set(links))
    problems += _tree_problems(links, joints) + _number_problems(root) + physical_problems(root)
    return problems + _needed_joint_problems(root, needed) + _mesh_problems(root, folder)


def _name_problems(kind: str, names: list[str | None]) -> list[str]:
    problems, seen = [], set()
    for i, name in enumerate(names):
        if not name:
            problems.append(f"{kind} #{i + 1} has no name")
        elif name in seen:
            problems.append(f"duplicate {kind} name {name!r}")
        seen.add(name)
    return problems


def _joint_problems(joint: ET.Element, links: set[str | None]) -> list[str]:
    name = joint.get("name") or "?"
    problems = []
    jtype = joint.get("type")
    if jtype not in JOINT_TYPES:
        problems.append(f"joint {name!r}: unknown type {jtype!r} (one of {', '.join(JOINT_TYPES)})")
    for role in ("parent", "child"):
        el = joint.find(role)
        link = el.get("link") if el is not None else None
        if link is None:
            problems.append(f"joint {name!r}: no <{role} link=...>")
        elif link not in links:
            problems.append(f"joint {name!r}: {role} link {link!r} does not exist")
    if jtype in _LIMITED:
        problems += _limit_problems(name, joint.find("limit"))
    return problems


def _limit_problems(name: str, limit: ET.Element | None) -> list[str]:
    if limit is None:
        return [f"joint {name!r}: a revolute or prismatic joint needs <limit lower upper effort velocity>"]
    values = {}
    for key in ("lower", "upper", "effort", "velocity"):
        raw = limit.get(key, "0" if key in ("lower", "upper") else None)
        try:
            values[key] = float(raw) if raw is not None else math.nan
        except ValueError:
            return [f"joint {name!r}: limit {key}={raw!r} is not a number"]
        if not math.isfinite(values[key]):
            return [f"joint {name!r}: limit {key} missing or not finite"]
    if values["lower"] > values["upper"]:
        return [f"joint {name!r}: limit lower {values['lower']} > upper {values['upper']}"]
    return []


def _tree_problems(links: list[str | None], joints: list[ET.Element]) -> list[str]:
    """The links must form one tree: one root, each link the child of one joint."""
    parent_of: dict[str | None, str | None] = {}
    problems = []
    for joint in joints:
        child, parent = joint.find("child"), joint.find("parent")
        if child is None or parent is None:
            continue
        c, par = child.get("link"), parent.get("link")
        if c in parent_of:
            problems.append(f"link {c!r} is the child of more than one joint")
        parent_of[c] = par
    roots = [name for name in links if name and name not in parent_of]
    if len(roots) != 1:
        what = ", ".join(repr(r) for r in roots) if roots else "none (a cycle)"
        problems.append(f"expected one root link, found {len(roots)}: {what}")
    return problems + _cycle_problems(parent_of)


def _cycle_problems(parent_of: dict[str | None, str | None]) -> list[str]:
    for start in parent_of:
        seen, link = {start}, parent_of[start]
        while link in parent_of:
            if link in seen:
                return [f"joints form a cycle through link {link!r}"]
            seen.add(link)
            link = parent_of[link]
    return []


# (element path, attribute, how many numbers, must they be > 0)
_NUMBERS = (
    (".//origin", "xyz", 3, False), (".//origin", "rpy", 3, False), ("joint/axis", "xyz", 3, False),
    (".//geometry/box", "size", 3, True), (".//geometry/cylinder", "radius", 1, True),
    (".//geometry/cylinder", "length", 1, True), (".//geometry/sphere", "radius", 1, True),
    (".//geometry/mesh", "scale", 3, True),
)


def _floats(raw: str | None) -> list[float]:
    if raw is None:
        return []
    try:
        return [float(v) for v in raw.split()]
    except ValueError:
        return []


def _number_problems(root: ET.Element) -> list[str]:
    """Numbers PyBullet would take on trust: finite, the right count, sizes > 0."""
    problems = []
    for path, attr, count, positive in _NUMBERS:
        for el in root.findall(path):
            raw = el.get(attr)
            if raw is None:
                continue
            values = _floats(raw)
            if len(values) != count or not all(math.isfinite(v) and (v > 0 or not positive) for v in values):
                problems.append(f"<{el.tag} {attr}={raw!r}>: expected {count} finite number(s)"
                                + (" > 0" if positive else ""))
    return problems


# ---- physics: masses, inertias, axes, wheels, limits ------------------------------

def physical_problems(root: ET.Element) -> list[str]:
    """What would load but move meaninglessly (module docstring)."""
    problems = []
    for link in root.findall("link"):
        inertial = link.find("inertial")
        if inertial is not None:
            problems += _inertial_problems(f"link {link.get('name')!r}", inertial)
    for joint in root.findall("joint"):
        where = f"joint {joint.get('name')!r}"
        problems += _axis_problems(where, joint.find("axis"))
        problems += _limit_value_problems(where, joint.find("limit"))
    return problems + _wheel_problems(root)


def _inertial_problems(where: str, inertial: ET.Element) -> list[str]:
    mass, inertia = inertial.find("mass"), inertial.find("inertia")
    if mass is None or inertia is None:
        return [f"{where}: <inertial> needs <mass value> and <inertia ixx ... izz>"]
    m = _floats(mass.get("value", ""))
    lo, hi = MASS_RANGE
    problems = []
    if len(m) != 1 or not lo <= m[0] <= hi:
        problems.append(f"{where}: <mass value={mass.get('value')!r}>: expected a mass in [{lo:g}, {hi:g}] kg")
    return problems + _inertia_problems(where, inertia)


_INERTIA_KEYS = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")


def _inertia_problems(where: str, inertia: ET.Element) -> list[str]:
    """Finite moments >= 0, a positive definite matrix, a + b >= c for its principal moments."""
    values = {}
    for key in _INERTIA_KEYS:
        raw = inertia.get(key, "0" if key in ("ixy", "ixz", "iyz") else "nan")
        v = _floats(raw)
        if len(v) != 1 or not math.isfinite(v[0]) or (key in ("ixx", "iyy", "izz") and v[0] < 0):
            return [f"{where}: <inertia {key}={inertia.get(key)!r}>: expected a finite number"
                    + (" >= 0" if key in ("ixx", "iyy", "izz") else "")]
        values[key] = v[0]
    ixx, ixy, ixz, iyy, iyz, izz = (values[k] for k in _INERTIA_KEYS)
    a, b, c = np.linalg.eigvalsh(np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]]))
    shown = " ".join(f"{k}={values[k]:g}" for k in _INERTIA_KEYS)
    if not a > 0:
        return [f"{where}: <inertia {shown}>: not positive definite (principal moments "
                f"{a:g}, {b:g}, {c:g} kg m^2)"]
    if a + b < c * (1 - TRIANGLE_RTOL):
        return [f"{where}: <inertia {shown}>: principal moments {a:g} + {b:g} < {c:g} "
                "(no real body has them: the triangle inequality fails)"]
    return []


def _axis_problems(where: str, axis: ET.Element | None) -> list[str]:
    if axis is None or axis.get("xyz") is None:
        return []  # the URDF default, 1 0 0
    v = _floats(axis.get("xyz"))
    if len(v) != 3 or not all(math.isfinite(x) for x in v):
        return []  # _number_problems says so
    norm = math.sqrt(sum(x * x for x in v))
    if abs(norm - 1) > AXIS_TOLERANCE:
        return [f"{where}: <axis xyz={axis.get('xyz')!r}>: expected a unit vector, its length is {norm:g}"]
    return []


def _limit_value_problems(where: str, limit: ET.Element | None) -> list[str]:
    """Whatever a <limit> says is finite, and effort and velocity are >= 0 (any joint type)."""
    if limit is None:
        return []
    for key in ("lower", "upper", "effort", "velocity"):
        raw = limit.get(key)
        if raw is None:
            continue
        v = _floats(raw)
        if len(v) != 1 or not math.isfinite(v[0]) or (key in ("effort", "velocity") and v[0] < 0):
            return [f"{where}: <limit {key}={raw!r}>: expected a finite number"
                    + (" >= 0" if key in ("effort", "velocity") else "")]
    return []


def _wheel_problems(root: ET.Element) -> list[str]:
    """A wheel is the child link of a continuous joint; its collision radii lie in WHEEL_RADIUS."""
    links = {link.get("name"): link for link in root.findall("link")}
    lo, hi = WHEEL_RADIUS
    problems = []
    for joint in root.findall("joint[@type='continuous']"):
        child = joint.find("child")
        link = links.get(child.get("link") if child is not None else None)
        if link is None:
            continue
        name = link.get("name")
        for shape in link.findall("collision/geometry/*[@radius]"):
            r = _floats(shape.get("radius"))
            if len(r) == 1 and not lo <= r[0] <= hi:
                problems.append(f"link {name!r} (the wheel of joint {joint.get('name')!r}): "
                                f"<{shape.tag} radius={shape.get('radius')!r}>: expected a wheel radius "
                                f"in [{lo:g}, {hi:g}] m")
    return problems


# ---- what the caller needs: joints, mesh files -----------------------------------

def _needed_joint_problems(root: ET.Element, needed: tuple[str, ...]) -> list[str]:
    present = {joint.get("name") for joint in root.findall("joint")}
    missing = [name for name in needed if name not in present]
    return [f"URDF lacks the joint(s) {', '.join(missing)}"] if missing else []


def _mesh_problems(root: ET.Element, folder: Path | None) -> list[str]:
    """Each <mesh filename> (relative to the URDF's folder, or absolute, or file://) is a
    regular file of at most 10 MB; other URLs (package://) PyBullet cannot resolve here."""
    if folder is None:
        return []
    problems = []
    for mesh in root.iter("mesh"):
        name = mesh.get("filename", "")
        path = name[len("file://"):] if name.startswith("file://") else name
        if "://" in path or not path:
            problems.append(f"<mesh filename={name!r}>: expected a file path (relative to the URDF's folder)")
            continue
        try:
            check_input_file(folder / path)
        except (OSError, ValueError) as err:  # ValueError: a NUL byte in the name
            problems.append(f"<mesh filename={name!r}>: cannot read {folder / path} "
                            f"({getattr(err, 'strerror', None) or err})")
            continue
        if why := mesh_problem(folder / path, name):
            problems.append(why)
    return problems
