# Writes OUTPUT: a C++ source defining vsplan::service::kOpenApiYaml with the
# contents of INPUT (a raw string literal with a delimiter YAML never has).
file(READ "${INPUT}" yaml)
file(WRITE "${OUTPUT}" "// Generated from api/openapi.yaml; do not edit.\n"
  "namespace vsplan::service {\nextern const char* const kOpenApiYaml;\n"
  "const char* const kOpenApiYaml = R\"vsplan_openapi(${yaml})vsplan_openapi\";\n}\n")
