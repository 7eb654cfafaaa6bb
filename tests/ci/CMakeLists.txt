# CI's scripts: a pass switched off without a reason fails the run, one off
# on purpose says why (tools/pass-switch.sh, docs/reliability.md#ci).
add_test(NAME ci.a_pass_switched_off_says_why_or_fails
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pass_switch_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(ci.a_pass_switched_off_says_why_or_fails PROPERTIES LABELS unit TIMEOUT 60)
