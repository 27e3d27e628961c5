"""active_hpe: active human pose estimation from a drone (ROS-free Python core)."""

# The generated messages (active_hpe.msg) live in the build's copy of this package: let one
# import of the package find both, whichever copy comes first on sys.path.
from pkgutil import extend_path

__path__ = extend_path(__path__, __name__)
