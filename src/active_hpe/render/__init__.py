"""CPU rendering of the simulated world and person (colour, metric depth, mask) and the RGB-D sensor model."""

from .renderer import Background, Lighting, Renderer, RenderResult

__all__ = ["Background", "Lighting", "Renderer", "RenderResult"]
