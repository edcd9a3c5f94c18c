"""Find shipped data (urdf/, worlds/, models/) in a checkout or an installed wheel."""
from __future__ import annotations

from pathlib import Path

_PKG = Path(__file__).resolve().parent


def data_dir(name: str) -> Path:
    """Directory `urdf` or `worlds`: inside the wheel, else at the checkout root."""
    for candidate in (_PKG / "_data" / name, _PKG.parent / name):
        if candidate.is_dir():
            return candidate
    raise FileNotFoundError(f"bulletnav data folder {name!r} not found near {_PKG}")


def urdf_path(name: str = "tricycle.urdf") -> Path:
    return data_dir("urdf") / name


def worlds_dir() -> Path:
    return data_dir("worlds")


def models_dir() -> Path:
    """Shipped weights live inside the package itself."""
    return _PKG / "models"
