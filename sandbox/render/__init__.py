"""Drawing results: off-screen GIF animations (pygame, imageio) and plots (matplotlib).

Rendering reads results and never steps physics, so reference and engine runs
animate alike."""
