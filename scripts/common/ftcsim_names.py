"""Names shared by the scripts that read ftcsim outputs: wheel order (eq. 2), the wheel pairs of the two-fault
study, and the case directory of `ftcsim sweep --per-run`."""
import os

WHEELS = ["front_left", "rear_left", "rear_right", "front_right"]  # wheel numbers 1..4
PAIRS = ["front", "rear", "left", "right", "primary_diagonal", "secondary_diagonal"]


def case_dir(sweep_dir, case):
    """DIR/cases/NNNNNN of `ftcsim sweep --per-run --out DIR`."""
    return os.path.join(sweep_dir, "cases", f"{int(case):06d}")
