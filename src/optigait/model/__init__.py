"""The gait2d musculoskeletal model: parameters, skeleton, muscles, contact -> CasADi Functions."""

from .gait2d import Model, ModelOptions
from .parameters import ParameterError, Parameters, load_parameters

__all__ = ["Model", "ModelOptions", "ParameterError", "Parameters", "load_parameters"]
