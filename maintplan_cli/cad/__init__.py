"""CAD input: STEP assemblies through OpenCASCADE (the ``step`` extra).

* ``cad.step.read_step(path) -> StepAssembly``: product structure, instances, unit, tessellation
* ``cad.faces.part_faces(shape) -> list[BrepFace]``: exact B-rep faces (plane, cylinder, cone, other)
* ``cad.model.step_assembly(path, ...) -> LoadedModel``: the relational model of a STEP assembly
"""
