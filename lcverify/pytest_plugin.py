"""pytest plugin: the suite's checks against an implementation, one test item per (scene, check).

    pytest --lcverify-solver=SPEC [--lcverify-level=N] [--lcverify-scenes=PATTERN]

``SPEC`` names the implementation as everywhere else (:func:`lcverify.protocol.load`):
``package.module:factory`` (``factory()`` returns an object with ``solve_<kind>`` methods), an
implementation object or class, or an entry-point name of the group ``lcverify.solvers``
(``reference``). What is collected:

- only the scenes whose problem kind the implementation solves (it has ``solve_<kind>``), in the
  geometries it declares (``geometries = ("planar",)``; a scene's geometry is its name's suffix,
  ``-planar`` or ``-axi``) and with the element degrees it declares (``element_orders = (1,)``:
  the scalar manufactured-solution scenes then run their P1 ladders only);
- never the scenes that run the reference solver themselves or check the model alone
  (problem kind None: ``hard-elastocapillary``, ``shear-uniform``, ...), unless SPEC is the
  reference solver;
- known failures (a scene's ``known_failures``) as strict xfail with the measured reason.

Items are ``lcverify::SCENE::CHECK``, so ``-k``, ``--lf`` and node ids select them; markers
``lcverify`` and the scene's family (``mms``, ``drops``, ``nematic``, ``energy``, ``hard``,
``paper``) select by ``-m``. A solver that raises fails each item of its scene with one line
(the traceback with ``-v``). Nothing of the suite is imported until ``--lcverify-solver`` is
given, so installing the plugin costs other test runs nothing.

Fixtures for hand-written tests: ``lcverify_implementation`` and ``lcverify_scene_run``.
"""

from __future__ import annotations

import fnmatch

import pytest

FAMILIES = ("mms", "drops", "nematic", "energy", "hard", "paper")
REFERENCE = ("reference", "reference_solver:make_solver")


def pytest_addoption(parser):
    group = parser.getgroup("lcverify")
    group.addoption(
        "--lcverify-solver",
        default=None,
        metavar="SPEC",
        help="implementation to verify: package.module:factory or an entry-point name",
    )
    group.addoption(
        "--lcverify-level",
        type=int,
        default=None,
        metavar="N",
        help="refinement level of every scene (default: each scene's default level)",
    )
    group.addoption(
        "--lcverify-scenes",
        default="*",
        metavar="PATTERN",
        help="run only the scenes whose names match this fnmatch pattern",
    )


def pytest_configure(config):
    config.addinivalue_line("markers", "lcverify: an item of the lcverify suite (scene::check)")
    for family in FAMILIES:
        config.addinivalue_line("markers", f"{family}: lcverify scenes of the {family} family")
    spec = config.getoption("lcverify_solver", None)
    if spec:
        from lcverify.errors import SettingError
        from lcverify.protocol import implementation

        try:
            config._lcverify_impl = implementation(spec)
        except (SettingError, TypeError, ImportError) as exc:
            raise pytest.UsageError(f"--lcverify-solver={spec}: {exc}") from None


def _family(scene) -> str:
    parts = type(scene).__module__.split(".")
    family = parts[2] if len(parts) > 2 and parts[:2] == ["lcverify", "scenes"] else ""
    return family if family in FAMILIES else "lcverify"


def _geometry(name: str) -> str | None:
    if name.endswith("-planar"):
        return "planar"
    if name.endswith("-axi"):
        return "axisymmetric"
    return None


def _settings_for(scene, impl):
    """The scene's default settings fitted to what the implementation declares."""
    from lcverify.protocol import solver_for

    settings = scene.resolve()
    if scene.problem_kind:
        settings["solver"] = solver_for(impl, scene.problem_kind)
    orders = getattr(impl, "element_orders", None)
    if orders is not None and "degrees" in scene.settings:
        settings["degrees"] = ",".join(str(d) for d in sorted(orders) if d in (1, 2)) or "1"
    return settings


def _excluded(scene, impl, is_reference: bool) -> str | None:
    """Why a scene is not collected for this implementation, or None."""
    from lcverify.protocol import solver_for

    if scene.problem_kind is None:
        return None if is_reference else "runs the reference solver or checks the model itself"
    if solver_for(impl, scene.problem_kind) is None:
        return f"the implementation has no solve_{scene.problem_kind}"
    geometries = getattr(impl, "geometries", None)
    if geometries is not None and _geometry(scene.name) not in (None, *geometries):
        return f"the implementation declares geometries {tuple(geometries)}"
    return None


class _Runs:
    """Each scene runs once, on the first of its items; later items read the cached verdicts
    (or the exception the run raised)."""

    def __init__(self, impl, level):
        self.impl, self.level, self.cache = impl, level, {}

    def verdicts(self, scene):
        if scene.name not in self.cache:
            try:
                level = scene.default_level if self.level is None else self.level
                run = scene.run(scene.check_level(level), _settings_for(scene, self.impl))
                self.cache[scene.name] = (run, {v.check: v for v in scene.judge(run)}, None)
            except Exception as exc:  # the implementation's error: reported on every item
                self.cache[scene.name] = (None, {}, exc)
        run, verdicts, error = self.cache[scene.name]
        if error is not None:
            raise SolverRaised(scene.name, error)
        return run, verdicts


class CheckFailed(AssertionError):
    pass


class SolverRaised(Exception):
    def __init__(self, scene: str, error: BaseException):
        super().__init__(
            f"{scene}: the run raised {type(error).__name__}: {str(error).splitlines()[0][:200]}"
        )
        self.error = error


class CheckItem(pytest.Item):
    def __init__(self, *, scene, check, runs, **kwargs):
        super().__init__(**kwargs)
        self.scene, self.check, self.runs = scene, check, runs

    def runtest(self):
        run, verdicts = self.runs.verdicts(self.scene)
        v = verdicts.get(self.check)
        if v is None:
            raise CheckFailed(
                f"scene {self.scene.name!r} produced no check {self.check!r}; it produced {sorted(verdicts)}"
            )
        if not v.passed:
            from lcverify.report.tables import markdown_table

            tables = "\n\n".join(f"table {name}:\n{markdown_table(t)}" for name, t in run.tables.items())
            raise CheckFailed(
                f"{self.scene.name}: {v.check}\n  value {v.value!r}, reference {v.reference!r}, "
                f"tolerance {v.tolerance!r}\n  {v.detail}\n\n{tables}"
            )

    def repr_failure(self, excinfo, style=None):
        if isinstance(excinfo.value, CheckFailed):
            return str(excinfo.value)
        if isinstance(excinfo.value, SolverRaised):
            if self.config.getoption("verbose") > 0:
                import traceback

                tb = "".join(traceback.format_exception(excinfo.value.error))
                return f"{excinfo.value}\n{tb}"
            return str(excinfo.value)
        return super().repr_failure(excinfo)

    def reportinfo(self):
        return self.path, None, f"lcverify {self.name}"


@pytest.hookimpl(tryfirst=True)
def pytest_collection_modifyitems(session, config, items):
    """Add the items before -k, -m and --lf select among them (tryfirst)."""
    impl = getattr(config, "_lcverify_impl", None)
    if impl is None:
        return
    from lcverify import scenes

    spec = config.getoption("lcverify_solver")
    is_reference = spec in REFERENCE or type(impl).__module__.startswith("reference_solver")
    runs = _Runs(impl, config.getoption("lcverify_level"))
    pattern = config.getoption("lcverify_scenes")
    added = 0
    for name in scenes.names():
        scene = scenes.get(name)
        if not fnmatch.fnmatch(name, pattern) or _excluded(scene, impl, is_reference):
            continue
        for check in scene.check_names(_settings_for(scene, impl)):
            node = f"lcverify::{name}::{check}"  # its own id, not session::..., so --lf finds it again
            item = CheckItem.from_parent(session, name=node, nodeid=node, scene=scene, check=check, runs=runs)
            item.add_marker("lcverify")
            item.add_marker(_family(scene))
            if check in scene.known_failures:
                item.add_marker(pytest.mark.xfail(reason=scene.known_failures[check], strict=True))
            items.append(item)
            added += 1
    config._lcverify_added = added


def pytest_report_collectionfinish(config, start_path, items):
    added = getattr(config, "_lcverify_added", None)
    if added is not None:
        spec = config.getoption("lcverify_solver")
        return f"lcverify: {added} items (scene::check) for --lcverify-solver={spec}"
    return None


@pytest.fixture(scope="session")
def lcverify_implementation(request):
    """The implementation named by --lcverify-solver (the reference solver when none is given)."""
    from lcverify.protocol import implementation

    return getattr(request.config, "_lcverify_impl", None) or implementation("reference_solver:make_solver")


@pytest.fixture
def lcverify_scene_run(lcverify_implementation):
    """run(scene_name, level=None, **settings) -> (Run, {check: Verdict}) with the implementation."""
    from lcverify import scenes
    from lcverify.protocol import solver_for

    def run(name, level=None, **overrides):
        scene = scenes.get(name)
        settings = scene.resolve(overrides)
        if scene.problem_kind:
            settings["solver"] = solver_for(lcverify_implementation, scene.problem_kind)
        result = scene.run(scene.check_level(scene.default_level if level is None else level), settings)
        return result, {v.check: v for v in scene.judge(result)}

    return run
