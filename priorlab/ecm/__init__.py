"""Exploration Control Modules (Sec. 3.2): how the executed action is chosen from many sources."""

from priorlab._lazy import lazy_exports

_EXPORTS = {
    "ECM": ".base",
    "check_source_distributions": ".base",
    "mixture_distribution": ".base",
    "Mixture": ".mixture",
    "check_weights": ".mixture",
    "Multiplexor": ".multiplexor",
    "AdaptiveMixture": ".adaptive",
    "PolicyReuse": ".rivals",
    "RollIn": ".rivals",
    "ProductMixture": ".rivals",
}
__all__ = sorted(_EXPORTS)
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
