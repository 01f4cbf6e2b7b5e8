# Filled in by the planning work.
