# The AWS RoboMaker bookstore (../shared/corpus, read as its authors ship it): missions between
# the entrance, the aisles, the tables and the info desk. Used by the corpus tests (ctest -L corpus)
# with edu_mecanum_small and the omniRob, faults none and 24.
name: bookstore
description: "AWS RoboMaker bookstore, unmodified: 141 included models, collision meshes in COLLADA"
robot: ../../robot/kuka_omnirob.yaml
goal_tolerance_m: 0.5
obstacles:
  - sdf: ../../../shared/corpus/aws-robomaker-bookstore-world/worlds/bookstore.world
    model_paths: [../../../shared/corpus/aws-robomaker-bookstore-world/models]
    skip_missing_models: true  # one model names its collision mesh in another letter case
missions:
  - {name: entrance_to_desk, start: [-3, -6.3, 0], goal: [-1.5, 6.3]}
  - {name: desk_to_east_aisle, start: [-1.5, 6.3, 0], goal: [6.3, 1.2]}
  - {name: east_to_west_corridor, start: [6.5, -6.3, 3.14159], goal: [-6.5, -6.3]}
  - {name: tables_to_north_west, start: [3.5, -3.5, 0], goal: [-5.5, 6.2]}
  - {name: centre_to_west_shelves, start: [0.3, -3.0, 0], goal: [-4.0, 2.0]}
  - {name: north_west_to_east_tables, start: [-4.0, 5.8, 0], goal: [6.5, -4.0]}
