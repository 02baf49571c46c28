# The worm arm's drive-train plant model.
