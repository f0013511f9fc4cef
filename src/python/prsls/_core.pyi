"""Type stubs of prsls's compiled core (src/python/module.cpp), for editors and type checkers."""
from typing import Any, Dict, List, Optional, Union

import numpy as np
import numpy.typing as npt

__version__: str

Value = Union[str, float, int, bool]
Height = Union[str, float, None]

class InputError(ValueError):
    """Bad input: str() is the program's one-line message."""
    file: str
    line: int
    key: str
    reason: str

class Scenario:
    """A validated scenario (immutable)."""
    @staticmethod
    def load(path: str) -> Scenario: ...
    @staticmethod
    def from_dict(values: Dict[str, Any], base_directory: str = ".", name: str = "<dict>") -> Scenario: ...
    def with_values(self, values: Dict[str, Value]) -> Scenario: ...
    @property
    def name(self) -> str: ...
    @property
    def file(self) -> str: ...
    @property
    def model(self) -> str: ...
    def to_yaml(self) -> str: ...

class Run:
    """A run's result."""
    @property
    def summary(self) -> Dict[str, Any]: ...
    @property
    def history(self) -> Dict[str, npt.NDArray[np.float64]]: ...
    @property
    def end_reason(self) -> str: ...
    @property
    def engine(self) -> str: ...

def run(
    scenario: Scenario,
    *,
    engine: str = "auto",
    formulation: Optional[str] = None,
    scheme: Optional[str] = None,
    piston_step: Optional[str] = None,
    accuracy: Optional[float] = None,
    integrator: Optional[str] = None,
    solver: Optional[str] = None,
    output_interval: Optional[str] = None,
    target_speed: Optional[str] = None,
    out: Optional[str] = None,
    force: bool = False,
) -> Run: ...
def activation(
    scenario: Scenario,
    *,
    from_: Height = None,
    to: Height = None,
    step: Height = None,
    altimeter_error: Height = None,
    cliff_margin: Height = None,
    altimeter_sd: Height = None,
    target_speed: Optional[str] = None,
    engine: str = "auto",
    formulation: Optional[str] = None,
    scheme: Optional[str] = None,
    accuracy: Optional[float] = None,
    integrator: Optional[str] = None,
    solver: Optional[str] = None,
    trigger_draws: int = 0,
    out: Optional[str] = None,
    force: bool = False,
) -> Dict[str, Any]: ...
def sweep(
    file: str,
    *,
    threads: int = 1,
    engine: Optional[str] = None,
    formulation: Optional[str] = None,
    scheme: Optional[str] = None,
    target_speed: Optional[str] = None,
    altimeter_error: Height = None,
    cliff_margin: Height = None,
    out: Optional[str] = None,
    force: bool = False,
) -> Dict[str, Any]: ...
def load_plugin(path: str) -> None: ...
def loaded_plugins() -> List[str]: ...
