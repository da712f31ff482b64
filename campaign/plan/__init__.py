"""The plan language: one YAML file describes a whole test campaign."""

from .loader import load_plan, parse_plan, plan_checksum
from .schema import SIGNALS, Plan, Test

__all__ = ["Plan", "Test", "SIGNALS", "load_plan", "parse_plan", "plan_checksum"]
