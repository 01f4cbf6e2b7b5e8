# Benchmarks are added by the planning and control work.
