name: t
network:
  inertias:
    - name: a
      inertia: !!python/name:os.getcwd
