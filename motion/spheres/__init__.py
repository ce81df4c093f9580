"""The compiled sphere model in front of PyBullet: spheres fitted to each link (``build``,
``primitives``, ``layout``), the checker (``checker``: ``SphereChecker``), its numba kernels
(``kernel``, ``walk``, ``table_lookup``, ``pair_tables``, cached by ``numba_cache``) and the
lower bounds that certification steps on (``bounds``, ``speed``)."""
