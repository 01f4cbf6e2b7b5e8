# Whole-program tests: the CLI and the installed package.
