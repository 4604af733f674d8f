# The README's option table must be exactly what the Options structs say
# (regenerate it with scripts/update_readme_options.sh).
add_test(NAME readme_option_table_is_current
  COMMAND bash -c "diff <(\"$<TARGET_FILE:iaco3d_plan>\" --options-table) <(sed -n '/<!-- BEGIN OPTIONS/,/<!-- END OPTIONS/p' \"${PROJECT_SOURCE_DIR}/README.md\" | sed '1d;$d')")
