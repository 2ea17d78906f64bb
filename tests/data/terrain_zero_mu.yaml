name: ice that is too slippery
friction_coefficient: 0
