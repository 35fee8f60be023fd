"""Pure-numpy models of the three programs of CAL report YB-2684-V-5 (1969).

``reference`` is the truth the physics engine is checked against.  It imports
numpy and the standard library only, never ``sandbox``, pymunk or pygame.
"""
