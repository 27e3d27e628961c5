"""pytest runs against the sources in src/ (not a stale installed copy); the generated messages
are found in the build through the package's extended __path__."""

import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "src"))
