# deploy/k8s and deploy/compose.yaml checked against the image's build files and the real quadify-server.
add_test(NAME deploy.manifests
  COMMAND ${QUADIFY_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/manifests_test.py
    $<TARGET_FILE:quadify-server> $<TARGET_FILE:quadify> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties(deploy.manifests PROPERTIES TIMEOUT 120)
