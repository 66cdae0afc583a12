morphnav_add_library(planning
  SOURCES grid_astar.cpp grid_path_smoother.cpp replan_policy.cpp
          motion_validity.cpp roadmap.cpp mm_prm.cpp multimodal_astar.cpp multimodal_plan.cpp
          plan_extraction.cpp plan_refinement.cpp multimodal_planner.cpp lattice_oracle.cpp
          landmarks.cpp
  DEPS morphnav::core morphnav::robot morphnav::mapping Threads::Threads)
