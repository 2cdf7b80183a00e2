# Catalog of known objects (pushgrasp_ros/catalog.py).  A detection is matched to an
# entry by id or alias (an instance suffix such as "_2" or "#2" is ignored; sizes
# within 2 cm), or by
# shape and dimensions within a tolerance (default 5 mm); it then plans with the
# entry's dimensions, whose capture regions are precomputed (`pushgrasp cache warm`,
# and the node at start).  Units: metres.  Boxes: x, y = footprint, z = height.
#
# Sources:
#   herb: Dogar & Srinivasa, IROS 2010, HERB's objects, as in shared/notes/robot-facts.md.
#   ycb:  Calli, Walsman, Singh, Srinivasa, Abbeel, Dollar, "Benchmarking in Manipulation
#         Research: The YCB Object and Model Set and Benchmarking Protocols",
#         IEEE Robotics & Automation Magazine 22(3), 2015, Table 1 (dimensions in mm);
#         boxes stand upright on their smallest face.
objects:
  juice_bottle:
    shape: cylinder
    dims: {radius: 0.034, height: 0.177}
    source: herb
  fuze_bottle:
    shape: cylinder
    dims: {radius: 0.036, height: 0.216}
    source: herb
  poptarts:
    shape: box
    dims: {x: 0.093, y: 0.097, z: 0.141}
    aliases: [pop_tarts]
    source: herb
  cracker_box:
    shape: box
    dims: {x: 0.062, y: 0.162, z: 0.208}
    source: herb
  juice_box:
    shape: box
    dims: {x: 0.039, y: 0.058, z: 0.113}
    source: herb
  chips_can:
    shape: cylinder
    dims: {radius: 0.0375, height: 0.250}
    aliases: [ycb_001_chips_can]
    source: ycb 001 (75 x 250 mm)
  master_chef_can:
    shape: cylinder
    dims: {radius: 0.051, height: 0.139}
    aliases: [coffee_can, ycb_002_master_chef_can]
    source: ycb 002 (102 x 139 mm)
  ycb_cracker_box:
    shape: box
    dims: {x: 0.060, y: 0.158, z: 0.210}
    aliases: [ycb_003_cracker_box]
    source: ycb 003 (60 x 158 x 210 mm)
  sugar_box:
    shape: box
    dims: {x: 0.038, y: 0.089, z: 0.175}
    aliases: [ycb_004_sugar_box]
    source: ycb 004 (38 x 89 x 175 mm)
  tomato_soup_can:
    shape: cylinder
    dims: {radius: 0.033, height: 0.101}
    aliases: [soup_can, ycb_005_tomato_soup_can]
    source: ycb 005 (66 x 101 mm)
  potted_meat_can:
    shape: box
    dims: {x: 0.050, y: 0.097, z: 0.082}
    aliases: [spam, ycb_010_potted_meat_can]
    source: ycb 010 (50 x 97 x 82 mm)
