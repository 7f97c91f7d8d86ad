"""The scene registry: every scene the suite knows, by name."""

from __future__ import annotations

from lcverify.scenes.anchoring_mappings import AnchoringMappings
from lcverify.scenes.base import Scene, SettingError, Verdict
from lcverify.scenes.defect_annihilation import SCENES as DEFECT_SCENES
from lcverify.scenes.energy_decay import SCENES as ENERGY_SCENES
from lcverify.scenes.hard_cases import SCENES as HARD_SCENES
from lcverify.scenes.hard_drops import SCENES as HARD_DROP_SCENES
from lcverify.scenes.hard_nematic import SCENES as HARD_NEMATIC_SCENES
from lcverify.scenes.mms_chns import SCENES as MMS_CHNS_SCENES
from lcverify.scenes.mms_nematic import SCENES as MMS_NEMATIC_SCENES
from lcverify.scenes.mms_scalar import SCENES as MMS_SCALAR_SCENES
from lcverify.scenes.retraction import SCENES as RETRACTION_SCENES
from lcverify.scenes.saturn_ring import SCENES as SATURN_SCENES
from lcverify.scenes.seed_cases import SCENES as SEED_CASE_SCENES
from lcverify.scenes.seed_fig5 import SCENES as SEED_FIG5_SCENES
from lcverify.scenes.static_drop import SCENES as STATIC_DROP_SCENES

_SCENES: dict[str, Scene] = {}


def register(scene: Scene) -> Scene:
    if scene.name in _SCENES:
        raise ValueError(f"scene {scene.name!r} is registered twice")
    _SCENES[scene.name] = scene
    return scene


def get(name: str) -> Scene:
    if name not in _SCENES:
        raise SettingError(f"unknown scene {name!r}; known scenes: {', '.join(names())}")
    return _SCENES[name]


def names() -> list[str]:
    return sorted(_SCENES)


def quick_names() -> list[str]:
    """The scenes of the quick suite (``make verify``): all but those marked ``quick = False``,
    long sweeps whose stored runs the report still lists (``lcverify report --scenes NAME``)."""
    return [n for n in names() if getattr(_SCENES[n], "quick", True)]


register(AnchoringMappings())
for _scene in (
    MMS_SCALAR_SCENES
    + MMS_CHNS_SCENES
    + MMS_NEMATIC_SCENES
    + RETRACTION_SCENES
    + STATIC_DROP_SCENES
    + SATURN_SCENES
    + DEFECT_SCENES
    + SEED_CASE_SCENES
    + SEED_FIG5_SCENES
    + ENERGY_SCENES
    + HARD_SCENES
    + HARD_DROP_SCENES
    + HARD_NEMATIC_SCENES
):
    register(_scene)

__all__ = ["Scene", "SettingError", "Verdict", "get", "names", "register"]
