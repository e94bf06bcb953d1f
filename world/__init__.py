"""world: terrain and friction fields, vehicle parameters and crawler contact dynamics (pure).

Modules: ``world.state`` (state columns, ``make_state``), ``world.fields`` (``FieldSpec``,
``build_field``, ``Fields``), ``world.field_batch`` (many worlds in one batch),
``world.vehicle`` (``VehicleParams``), ``world.dynamics`` (``step``), ``world.geometry``
(rotation, attitude from the normal), ``world.spline`` (pure numpy bicubic splines),
``world.errors``.  Importing this package does not import scipy.
"""
