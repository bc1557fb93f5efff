"""The user files' schemas: scenario, sweep, gait-optimizer and gait files, declared once.

Each file is a tree of :class:`Section` models (pydantic v2, ``extra="forbid"``, strict types).
Validation, the defaults and the key reference ``docs/scenario.md`` (``python -m contourwalk.config.schema``)
all come from these classes.  :func:`validate` turns pydantic's errors into the one-line
:class:`~contourwalk.config.errors.ConfigError` ``file: key: what was expected``.

A new key is one field in the section that holds it, e.g. in :class:`ControllerSection`::

    my_gain: float = Field(1.0, gt=0, description="what it does (unit)")

The ``model`` section is :class:`~contourwalk.config.model_params.ModelParams` itself, the parameters the plant is
built from.  The validated files are the objects the code uses: a run reads its scenario's keys from the
:class:`ScenarioFile` (``Scenario.file``; the loop its ``guard`` and ``faults``), gait optimize its
:class:`OptimizerFile`.
"""

from contourwalk.config.gait_schema import (  # noqa: F401
    BoundsSection,
    ConstraintsSection,
    GaitCoefficients,
    GaitFamilyFile,
    GaitFile,
    GuessSection,
    OptimizerFile,
    SmoothnessSection,
    SolverSection,
)
from contourwalk.config.model_params import MIN_TIMESTEP, ModelParams  # noqa: F401
from contourwalk.config.names import ERROR_KEYS, OUTPUT_UNITS  # noqa: F401
from contourwalk.config.reference import FILES, reference, reference_table  # noqa: F401
from contourwalk.config.scenario_schema import (  # noqa: F401
    CONTROLLER_TYPES,
    MAX_DURATION,
    MAX_PUSH,
    SD_FORMS,
    ConstantSd,
    ControllerSection,
    DisturbancesSection,
    ErrorsSection,
    FaultsSection,
    GuardSection,
    InitialSection,
    NoiseSection,
    PaperSd,
    PeriodicSd,
    PiecewiseSd,
    PushSection,
    ScenarioFile,
    SdSection,
    VideoSection,
    WrenchConstraintSection,
    key_unit,
)
from contourwalk.config.sweep_schema import ParameterSpec, PlotSection, SuccessSection, SweepFile  # noqa: F401
from contourwalk.config.validation import PlainName, Section, config_error, fail, validate  # noqa: F401

if __name__ == "__main__":
    import sys

    sys.stdout.write(reference())
