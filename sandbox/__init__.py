"""The crash sandbox: everything a user touches (command line, files, and in later
rooms the Pymunk engine and the renderer).  It imports `reference`; never the reverse."""
