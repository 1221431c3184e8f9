# flydar-contract: publish, receive and check every contract type over Fast DDS (two processes).
flydar_add_library(flydar_contract_samples SOURCES samples.cpp PUBLIC_DEPS flydar_dds)
flydar_add_executable(contract SOURCES main.cpp DEPS flydar_contract_samples flydar_dds)
