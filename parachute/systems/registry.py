"""The one registry of models: a name, a parameter class, a model class and a kernel each.

A model joins the package by one call, :func:`register`, with a :class:`ModelEntry`:

* the parameter files whose fields only its parameter class has load as that class
  (:func:`load_toml`);
* :func:`model_class` finds its model class from a parameter set, so a
  :class:`~parachute.integrate.simulate.Trajectory` summarizes and tabulates itself;
* the compiled path flies its packed vectors with its kernel's ``rhs`` (the kernel's id is
  ``p[0]``) and takes the kernel's stiff part, its entry's :class:`StiffPart`, implicitly
  where the model declares one
  (:attr:`~parachute.systems.contract.Capability.STIFF_DAMPER`).

The package's models (rigid, two-body, riser) are registered below; ``book/extending.md`` registers a
third.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, fields
from pathlib import Path

from ..core import kernel, kernel9, kernel9_open, kernel_open, kernel_riser
from ..model.params import Parachute, load_toml as _load_parameter_file, read_parameter_table
from .contract import CONTRACT, Capability
from .inflating import InflatingModel, InflatingParachute, TwoBodyInflatingModel, TwoBodyInflatingParachute
from .rigid import RigidModel
from .riser import RiserModel, RiserParachute
from .twobody import TwoBodyModel, TwoBodyParachute

__all__ = ["StiffPart", "ModelEntry", "MODELS", "register", "entry_of", "entry_of_kernel", "model_class", "params_class",
           "load_toml"]  # fmt: skip


@dataclass(frozen=True)
class StiffPart:
    """A kernel's stiff part, which the compiled path's ROS34PW2 step takes implicitly.

    The part of the state derivative's Jacobian that makes an explicit step stiff, in the
    form of a damper across a joint: ``T = -D Q G`` on the generalized speeds, where D is a
    damping coefficient of the kernel's vector and ``C = G Q`` (3 x 3, symmetric positive
    definite) holds the rates of the relative modes per unit damping.

    Attributes
    ----------
    coupling : callable
        ``coupling(x, p, rho, gm, qm, cm)``, plain Python in the kernel's module (numba
        compiles it as it does ``rhs``): fills ``gm`` (3, m) with G, ``qm`` (m, 3) with Q
        and ``cm`` (3, 3) with C at the state ``x`` for the kernel's parameters ``p`` and the
        density ``rho`` [kg/m^3] (:func:`parachute.core.kernel9.damper_coupling`).
    damping : int
        Index of D [N m s/rad] in the kernel's own parameter vector (``p[1:]`` of a packed one).
    speeds : tuple of int
        The m state indices of the generalized speeds on which G and Q act, in their order.
    """

    coupling: Callable
    damping: int
    speeds: tuple

    def __post_init__(self):
        if not callable(self.coupling):
            raise TypeError(f"StiffPart.coupling must be a function, got {self.coupling!r}")
        if isinstance(self.damping, bool) or not isinstance(self.damping, int) or self.damping < 0:
            raise ValueError(f"StiffPart.damping must be an index >= 0, got {self.damping!r}")
        speeds = tuple(self.speeds)
        if (not speeds or any(isinstance(i, bool) or not isinstance(i, int) or i < 0 for i in speeds)
                or len(set(speeds)) != len(speeds)):  # fmt: skip
            raise ValueError(f"StiffPart.speeds must be distinct state indices >= 0, got {self.speeds!r}")
        object.__setattr__(self, "speeds", speeds)


@dataclass(frozen=True)
class ModelEntry:
    """One registered model.

    Attributes
    ----------
    name : str
        Its name (``"rigid"``, ``"two-body"``).
    params : type
        Its parameter class, a frozen dataclass subclass of :class:`~parachute.model.params.Parachute`.
    model : type
        Its model class (:mod:`parachute.systems.contract`).
    kernel : module or namespace
        Its kernel: ``KERNEL_ID`` and ``rhs(x, p, rho, g, cn, ct, out)``
        (:func:`parachute.core.kernel.rhs`'s signature), plain Python that numba compiles.
    stiff : StiffPart or None
        The kernel's stiff part, for a model class that declares
        :attr:`~parachute.systems.contract.Capability.STIFF_DAMPER` (and only for one).
    """

    name: str
    params: type
    model: type
    kernel: object
    stiff: StiffPart | None = None

    @property
    def kernel_id(self) -> int:
        """The kernel's id, ``p[0]`` of a packed vector."""
        return int(self.kernel.KERNEL_ID)

    @property
    def capabilities(self) -> Capability:
        """The model class's declared capabilities."""
        return self.model.capabilities


#: Every registered model, by name.
MODELS: dict[str, ModelEntry] = {}


def register(entry: ModelEntry) -> ModelEntry:
    """Register a model: its parameter files, its model class and its kernel, in one call.

    Parameters
    ----------
    entry : ModelEntry

    Returns
    -------
    ModelEntry
        ``entry`` (registering the same entry again does nothing).

    Raises
    ------
    TypeError
        If ``entry`` is not a ModelEntry, its parameter class is not a Parachute dataclass, or
        its model class lacks a name of the contract.
    ValueError
        If its name, parameter class or kernel id is taken by another entry, the model
        class's ``kernel_id`` is not its kernel's, or it declares
        :attr:`~parachute.systems.contract.Capability.STIFF_DAMPER` without a stiff part (or
        has one without declaring it).
    """
    if not isinstance(entry, ModelEntry):
        raise TypeError(f"register takes a ModelEntry, got {type(entry).__name__}")
    if not (isinstance(entry.params, type) and issubclass(entry.params, Parachute)):
        raise TypeError(f"{entry.name}: params must be a subclass of Parachute, got {entry.params!r}")
    missing = [n for n in CONTRACT if not hasattr(entry.model, n)]  # the contract, checked once here
    if missing:
        raise TypeError(f"{entry.name}: the model class {entry.model.__name__} lacks {', '.join(missing)} "
                        "(parachute.systems.contract)")  # fmt: skip
    if not isinstance(entry.model.capabilities, Capability):
        raise TypeError(f"{entry.name}: capabilities must be Capability flags, got {entry.model.capabilities!r}")
    kid = getattr(entry.kernel, "KERNEL_ID", None)
    if not isinstance(kid, int) or isinstance(kid, bool) or kid < 0 or not callable(getattr(entry.kernel, "rhs", None)):
        raise TypeError(f"{entry.name}: the kernel module needs an integer KERNEL_ID >= 0 and an rhs function")
    declares = bool(entry.model.capabilities & Capability.STIFF_DAMPER)
    if declares != (entry.stiff is not None):
        raise ValueError(f"{entry.name}: a model declaring STIFF_DAMPER registers its kernel's StiffPart, and only "
                         f"such a model (capabilities {entry.model.capabilities!r}, stiff {entry.stiff!r})")  # fmt: skip
    if entry.stiff is not None and not isinstance(entry.stiff, StiffPart):
        raise TypeError(f"{entry.name}: stiff must be a StiffPart, got {type(entry.stiff).__name__}")
    if entry.model.kernel_id != kid:
        raise ValueError(f"{entry.name}: the model class's kernel_id {entry.model.kernel_id} is not its "
                         f"kernel's KERNEL_ID {kid}")  # fmt: skip
    if MODELS.get(entry.name) == entry:
        return entry
    for other in MODELS.values():
        clash = ("name" if other.name == entry.name else "parameter class" if other.params is entry.params
                 else "kernel id" if other.kernel_id == kid else None)  # fmt: skip
        if clash:
            raise ValueError(f"{entry.name}: its {clash} is taken by the registered model {other.name!r}")
    MODELS[entry.name] = entry
    return entry


def entry_of(params) -> ModelEntry:
    """The entry registered for ``params``' class, or for its nearest registered base.

    Parameters
    ----------
    params : Parachute
        A parameter set.

    Returns
    -------
    ModelEntry

    Raises
    ------
    TypeError
        If ``params`` is not a Parachute.
    """
    by_class = {e.params: e for e in MODELS.values()}
    for c in type(params).__mro__:
        if c in by_class:
            return by_class[c]
    raise TypeError(f"params must be a Parachute, got {type(params).__name__}")


def entry_of_kernel(kernel_id) -> ModelEntry:
    """The entry whose kernel has id ``kernel_id`` (``p[0]`` of a packed vector).

    Parameters
    ----------
    kernel_id : int or float
        As ``p[0]`` holds it.

    Returns
    -------
    ModelEntry

    Raises
    ------
    ValueError
        If no registered model has that kernel id.
    """
    for e in MODELS.values():
        if float(e.kernel_id) == float(kernel_id):
            return e
    raise ValueError(f"no registered model has kernel id {kernel_id!r}; known: "
                     f"{', '.join(f'{e.kernel_id} ({e.name})' for e in MODELS.values())}")  # fmt: skip


def model_class(params) -> type:
    """The model class registered for ``params`` (:func:`entry_of`).

    Parameters
    ----------
    params : Parachute

    Returns
    -------
    type
        :class:`~parachute.systems.rigid.RigidModel` for a plain Parachute.
    """
    return entry_of(params).model


def params_class(keys) -> type:
    """The parameter class a file's own keys call for: Parachute, or the registered class holding them all.

    The keys decide, not what happens to be imported: a key that only a model's class has
    (``confluence``) selects that class.

    Parameters
    ----------
    keys : iterable of str

    Returns
    -------
    type
    """
    extra = set(keys) - {f.name for f in fields(Parachute)}
    if extra:
        for e in MODELS.values():
            if extra <= {f.name for f in fields(e.params)}:
                return e.params
    return Parachute


def load_toml(path, base: Parachute | None = None) -> Parachute:
    """Load a parameter set from a TOML file, as the class its keys call for (:func:`params_class`).

    Parameters
    ----------
    path : str or Path
        A file with a ``[parachute]`` table (:func:`parachute.model.params.load_toml`).
    base : Parachute, optional
        Values the file updates (then the file may name any subset of ``base``'s fields).

    Returns
    -------
    Parachute
        Or the registered subclass whose fields the file names.

    Raises
    ------
    ValueError
        For an unreadable file, an unknown or missing parameter, or an invalid value.
    """
    if base is not None:
        return _load_parameter_file(path, base)
    return _load_parameter_file(path, cls=params_class(read_parameter_table(Path(path))))


register(ModelEntry("rigid", Parachute, RigidModel, kernel))
#: The two-body kernel's stiff part: its joint damper on (v, ω1, ω2).
_JOINT_DAMPER = StiffPart(kernel9.damper_coupling, kernel9.I_JOINT_DAMPING,
                          (0, 1, 2, 3, 4, 5, kernel9.I_P2, kernel9.I_Q2, kernel9.I_R2))  # fmt: skip
register(ModelEntry("two-body", TwoBodyParachute, TwoBodyModel, kernel9, _JOINT_DAMPER))
register(ModelEntry("inflating", InflatingParachute, InflatingModel, kernel_open))
register(ModelEntry("two-body-inflating", TwoBodyInflatingParachute, TwoBodyInflatingModel, kernel9_open))
register(ModelEntry("riser", RiserParachute, RiserModel, kernel_riser))
