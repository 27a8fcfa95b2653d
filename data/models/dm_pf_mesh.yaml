# The Grand Challenge DM TKA knee (its OpenSim model imported where it lies, ../shared/geometry/grand-challenge-dm/
# beside the repository, given relative to this file) with the patellofemoral contact as the elastic foundation
# that DM.osim itself states (pf_contact model: mesh) instead of the import's default Hertz sphere. Nothing from
# the DM folder is copied here.
#
# Where each value comes from:
# - model: mesh. DM.osim's `pf_contact` is a Smith2018ArticularContactForce (casting mesh: the patellar button,
#   target: the femoral component), i.e. an elastic foundation between the two meshes, as trochlea's `mesh` model.
# - E and nu are not set here: the import gives the button the patella_implant Smith2018ContactMesh's
#   elastic_modulus and poissons_ratio (46.3 MPa, 0.46), and the mesh model uses the button's material on a
#   rigid femoral component. Both of DM.osim's meshes have the same E and nu, so JAM's lumped model (Bei & Fregly
#   2003 as implemented by Smith2018ArticularContactForce with use_lumped_contact_model: E and nu the means of the
#   two meshes', h the sum of their thicknesses, P = K d / h with K = (1 - nu) E / ((1 + nu)(1 - 2 nu))) has the
#   same K = 214 MPa.
# - layer_thickness_mm: 10, JAM's lumped h: the button's 5 mm plus the femoral component's 5 mm (both meshes'
#   `thickness` in DM.osim). Foundation stiffness K / h = 2.14e10 Pa/m. The import now gives model: mesh this h,
#   max_proximity and law from the .osim's pf_contact itself; they are written here so that the file says what
#   it runs (before, model: mesh took the button mesh's extent along its cap axis, 9.463 mm, and rays to 2 mm).
# - max_proximity_mm: 20, DM.osim's pf_contact max_proximity (0.02 m); min_proximity 0 is trochlea's fixed value.
# - law: linear, DM.osim's elastic_foundation_formulation.
# - hunt_crossley_damping_s_per_m is left at trochlea's default (OpenSim's contact has no damping).
# Measured against the default sphere model: docs/model-file.md, "The DM knee's PF contact".
opensim:
  model: ../../../shared/geometry/grand-challenge-dm/DM.osim
pf_contact:
  model: mesh
  layer_thickness_mm: 10
  max_proximity_mm: 20
  law: linear
