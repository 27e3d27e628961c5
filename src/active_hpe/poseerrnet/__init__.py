"""PoseErrNet: from one 2-D skeleton to the predicted HPE error at every hemisphere view.

Inference needs only numpy + onnxruntime (PoseErrNetRuntime); training, export and evaluation use
torch and live in their own modules (model, training, export, evaluation, robustness), imported
explicitly so that the HPE node never loads torch.
"""

from .runtime import PoseErrNetRuntime

__all__ = ["PoseErrNetRuntime"]
