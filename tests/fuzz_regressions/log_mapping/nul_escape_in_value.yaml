mass: "1.5\0e-5"
