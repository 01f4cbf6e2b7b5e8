# Filled in by the scenario work.
