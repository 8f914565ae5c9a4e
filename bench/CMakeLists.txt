# bench: targets are added here as the part is built (see README, Layout).
