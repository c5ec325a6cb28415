colour_scheme: dark
