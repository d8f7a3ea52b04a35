"""``python -m fidelity``: the same as ``compare-fidelity``."""
import sys

from fidelity.cli import main

sys.exit(main())
