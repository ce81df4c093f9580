TABLETOP_SITUATIONS=()
def generate_tabletop(seed, **o): raise NotImplementedError
