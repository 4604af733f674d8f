# time_limit_s bounds the whole request (issue 23 item 5): every stage polls the request's
# Termination; deadlines on the process's CPU clock, so the tests do not depend on the load.
iaco3d_add_test(iaco3d_test_time_limit SOURCES test_time_limit.cpp)
