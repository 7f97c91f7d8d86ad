"""Scenes: what to solve, at which level, and how to judge it.

A scene declares its settings (with defaults and allowed ranges), runs at a refinement level
to produce a :class:`~lcverify.runs.Run`, and judges a Run with checks that return
:class:`Verdict` rows. A scene's module opens with its equations and its cost.
"""

from __future__ import annotations

import math
import re
from abc import ABC, abstractmethod
from collections.abc import Callable
from dataclasses import asdict, dataclass
from typing import Any

from lcverify.errors import SettingError
from lcverify.results_format import MAX_INT, NUMBER, excerpt
from lcverify.runs import Run


def _strict(kind, text):
    """``text`` as ``kind`` (int, float, str, bool), or None when it is not one, strictly."""
    if isinstance(text, bool) or kind is bool:
        return text if isinstance(text, bool) and kind is bool else None
    if isinstance(text, kind):
        return text
    if kind is float and isinstance(text, int) and abs(text) <= MAX_INT:
        return float(text)
    if not isinstance(text, str):
        return None
    if kind is int:
        return int(text) if re.fullmatch(r"[+-]?\d{1,18}", text.strip(), re.ASCII) else None
    if kind is float:
        return float(text) if NUMBER.fullmatch(text.strip()) and len(text) <= 64 else None
    return kind(text)


@dataclass(frozen=True)
class Setting:
    """One adjustable input of a scene: its default, type and allowed values."""

    default: Any
    doc: str
    low: float | None = None
    high: float | None = None
    choices: tuple | None = None

    def parse(self, name: str, text: Any):
        """The value of ``text`` (a string from --set, or a typed value from run.json), checked.

        Numbers are read strictly: ASCII decimal digits only (``1_0``, other scripts' digits and
        full-width digits are refused, although Python's int() and float() accept them); an
        int setting takes no fraction, a number no bool.
        """
        kind = type(self.default)
        value = _strict(kind, text)
        if value is None:
            raise SettingError(
                f"setting {name!r}: cannot read {excerpt(text)} as {kind.__name__}"
                + (" (ASCII decimal digits only)" if kind in (int, float) else "")
            )
        if isinstance(value, float) and not math.isfinite(value):
            raise SettingError(f"setting {name!r} = {value!r}: must be finite")
        if self.choices is not None and value not in self.choices:
            raise SettingError(f"setting {name!r} = {value!r}: must be one of {list(self.choices)}")
        if self.low is not None and value < self.low:
            raise SettingError(f"setting {name!r} = {value!r}: must be >= {self.low}")
        if self.high is not None and value > self.high:
            raise SettingError(f"setting {name!r} = {value!r}: must be <= {self.high}")
        return value


@dataclass(frozen=True)
class Verdict:
    """One judged check: the value observed, the reference it was judged against, and how."""

    scene: str
    check: str
    value: float
    reference: float
    tolerance: float
    passed: bool
    detail: str = ""
    #: a sanity check: it guards against a broken run but no plausible error of the model or the
    #: discretisation moves it, so it is not counted as discriminating (the scene says why)
    sanity: bool = False

    def as_dict(self) -> dict:
        d = asdict(self)
        for k in ("value", "reference", "tolerance"):
            v = d[k]
            d[k] = None if v is None or (isinstance(v, float) and not math.isfinite(v)) else float(v)
        d["passed"] = bool(d["passed"])
        d["sanity"] = bool(d["sanity"])
        return d


class Scene(ABC):
    """Base class: subclasses set the class attributes and implement ``run`` and ``checks``."""

    name: str = ""
    summary: str = ""
    #: raised when what the scene runs or judges changes, so that results of another version are
    #: refused by ``check --from`` instead of judged by checks they were not made for
    version: int = 1
    settings: dict[str, Setting] = {}
    max_level: int = 3
    default_level: int = 0
    #: settings the report (make verify) uses, to keep the quick suite quick; {} = defaults
    report_settings: dict = {}
    #: checks this scene's reference run is known to fail, {check name: the measured reason}. They
    #: still fail (``lcverify check`` exits 1, the pytest plugin fails them); the report marks them
    #: KNOWN FAIL with the reason, and its test accepts a failure only when it is listed here.
    known_failures: dict[str, str] = {}
    #: checks that guard a run but cannot tell a right model from a wrong one, {check name: why};
    #: their verdicts carry ``sanity=True`` and the kill matrix does not count them
    sanity_checks: dict[str, str] = {}
    #: the problem kind an implementation must solve ("scalar", "coupled", "retraction"), or
    #: None for scenes that check the model itself
    problem_kind: str | None = None

    @abstractmethod
    def check_names(self, settings: dict[str, Any]) -> list[str]:
        """The checks ``checks`` will return for these settings (for one test item each)."""

    def resolve(self, overrides: dict[str, Any] | None = None) -> dict[str, Any]:
        """Defaults updated by ``overrides`` (strings from --set or typed values), validated."""
        values = {k: s.default for k, s in self.settings.items()}
        for key, text in (overrides or {}).items():
            if key not in self.settings:
                raise SettingError(
                    f"scene {self.name!r} has no setting {key!r}; it has {sorted(self.settings)}"
                )
            values[key] = self.settings[key].parse(key, text)
        self.check_settings(values)
        return values

    def check_settings(self, values: dict[str, Any]) -> None:
        """Checks that span settings or read a list setting against the scene's catalogue
        (a SettingError naming the setting); none by default."""
        return None

    def check_level(self, level: int) -> int:
        if not isinstance(level, int) or not 0 <= level <= self.max_level:
            raise SettingError(f"level = {level!r}: scene {self.name!r} has levels 0..{self.max_level}")
        return level

    @abstractmethod
    def run(
        self,
        level: int,
        settings: dict[str, Any],
        progress: Callable[[str], None] | None = None,
        workdir: str | None = None,
    ) -> Run:
        """Run at ``level``; long scenes checkpoint into ``workdir`` and resume from it."""

    @abstractmethod
    def checks(self, run: Run) -> list[Verdict]:
        """The verdicts on a run (this scene's or another code's, read back from its files)."""

    def versions(self) -> dict:
        """What a run's verdicts depend on, recorded in run.json's ``versions``: this scene's
        version, the manufactured catalogue's entries', the suite's."""
        from lcverify import __version__
        from lcverify.manufactured import catalogue

        entries = {name: catalogue.get(name).version for name in catalogue.names()}
        return {"scene": self.version, "catalogue": entries, "lcverify": __version__}

    def stamped(self, run: Run) -> Run:
        """``run`` with this scene's :meth:`versions` (before it is written)."""
        run.versions = self.versions()
        return run

    def check_versions(self, run: Run, where: str = "run.json") -> None:
        """Refuse results made by another version of this scene or of a catalogue entry."""
        if not run.versions:
            return
        stored = run.versions.get("scene", self.version)
        if stored != self.version:
            raise SettingError(
                f"{where}: field 'versions.scene': results of version {stored} of scene {self.name!r}, "
                f"whose checks are now version {self.version}; rerun the scene"
            )
        ours = self.versions()["catalogue"]
        for entry, v in run.versions.get("catalogue", {}).items():
            if entry in ours and ours[entry] != v:
                raise SettingError(
                    f"{where}: field 'versions.catalogue.{entry}': version {v}, the catalogue's is "
                    f"{ours[entry]}; rerun the scene"
                )

    def settings_of(self, run: Run, where: str = "run.json") -> dict[str, Any]:
        """The scene's settings as ``run`` records them (run.json's ``parameters``), each
        checked against its type and range, defaults for those not recorded; the level checked
        too. Other keys of ``parameters`` are values the run derived (e.g. ``cahn_used``) and
        are kept as they are."""
        given = {k: v for k, v in run.parameters.items() if k in self.settings}
        in_process = {k: v for k, v in given.items() if callable(v)}  # a solver handed over as an object
        try:
            self.check_level(run.level)
            return {**self.resolve({k: v for k, v in given.items() if k not in in_process}), **in_process}
        except SettingError as exc:
            raise SettingError(f"{where}: field 'parameters' or 'level': {exc}") from None

    def coverage(self, run: Run, settings: dict[str, Any]) -> list[str]:
        """What the checks need that ``run`` lacks (rungs, cases, a time window), one line each;
        [] when complete. Scenes with ladders or time windows override it."""
        return []

    def judge(self, run: Run) -> list[Verdict]:
        """:meth:`checks`, plus a failing verdict for each check the settings call for that the
        results could not give (a case or rung removed from a table drops its check), and one
        for each item :meth:`coverage` finds missing. A verdict covers what the scene requires,
        or fails naming what is missing."""
        settings = self.settings_of(run)
        verdicts = self.checks(run)
        got = {v.check for v in verdicts}
        for name in self.check_names(settings):
            if name not in got:
                verdicts.append(
                    self.verdict(
                        name, math.nan, math.nan, math.nan, False, "missing: the results lack its data"
                    )
                )
        for missing in self.coverage(run, settings):
            verdicts.append(
                self.verdict("coverage", math.nan, math.nan, math.nan, False, f"missing: {missing}")
            )
        return verdicts

    def status(self, v: Verdict) -> str:
        """PASS, KNOWN FAIL (listed in ``known_failures``) or **FAIL**, for the report."""
        if v.passed:
            return "PASS"
        return "KNOWN FAIL" if v.check in self.known_failures else "**FAIL**"

    def verdict(self, check: str, value, reference, tolerance, passed, detail: str = "") -> Verdict:
        return Verdict(
            self.name, check, value, reference, tolerance, bool(passed), detail, check in self.sanity_checks
        )

    def within(self, check: str, value: float, reference: float, rel_tol: float, detail: str = ""):
        """Verdict for |value - reference| <= rel_tol |reference| (NaN never passes)."""
        err = abs(value - reference) / abs(reference)
        return self.verdict(
            check, value, reference, rel_tol, bool(err <= rel_tol), detail or f"relative error {err:.3e}"
        )
