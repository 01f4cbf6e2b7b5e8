# Filled in by the report work.
