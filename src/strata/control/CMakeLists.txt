# Filled in by the control work.
