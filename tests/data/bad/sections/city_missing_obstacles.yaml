# A city section file for plan_obstacles_file_in_section.yaml: its obstacles_file is
# looked for next to this file (sections/), where there is none.
obstacles_file: plan_obstacles_file_bad_row.csv
