#pragma once
// The libFuzzer harnesses (fuzz/*_fuzzer.cc) each define FuzzOne(), which hands the bytes to
// one reader; fuzz_main.cc holds the libFuzzer entry points around it. A reader may reject its
// input only with mvtrack::InputError (a typed message naming the file); any other exception,
// a crash, a sanitizer report or a hang is a finding.

#include <string>

void FuzzOne(const std::string& bytes);
