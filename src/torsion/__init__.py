"""torsion: torsional vibration analysis of rotating-machinery shaft trains.

The data flow is one way::

    model file / Python -> Train -> assemble() -> System -> analysis -> result -> plot/report

Quick use::

    >>> import torsion
    >>> model = torsion.load_model("example:turbine-generator")
    >>> modes = torsion.natural_modes(torsion.assemble(model.train))
    >>> round(float(modes.frequency_hz[0]), 2)
    16.27

or, assembling once and computing each result once (what the report and the
commands use)::

    >>> analysis = torsion.Analysis(model)
    >>> analysis.modes() is analysis.modes()
    True
"""

from .analysis import (
    DampedModes,
    MassElasticTable,
    ModeResult,
    damped_modes,
    mass_elastic,
    natural_modes,
)
from .analysis.campbell import CampbellResult, campbell
from .analysis.forced import ResponseResult, frequency_response, harmonic_response
from .analysis.pipeline import Analysis
from .assembly import System, assemble
from .criteria import Verdicts, assess
from .errors import AnalysisError, ModelError, ModelFileError, TopologyError, TorsionError
from .excitation import HarmonicLoad, Operating, evaluate
from .io import bundled_examples, dumps, load_model, loads, save_model
from .model import GROUND, Gear, Inertia, Model, Shaft, Train

__version__ = "0.1.0"

__all__ = [
    "GROUND", "AnalysisError", "DampedModes", "Gear", "Inertia", "MassElasticTable", "Model",
    "ModelError", "ModelFileError", "ModeResult", "Shaft", "System", "TopologyError",
    "TorsionError", "Train", "assemble", "bundled_examples", "damped_modes", "dumps",
    "load_model", "loads", "mass_elastic", "natural_modes", "save_model",
    # excitation and Campbell (issue 4)
    "CampbellResult", "HarmonicLoad", "Operating", "campbell", "evaluate",
]
__all__ += ["ResponseResult", "frequency_response", "harmonic_response"]
__all__ += ["Verdicts", "assess"]  # acceptance criteria (issue 5)
__all__ += ["Analysis"]  # one analysis pipeline (issue 10)
