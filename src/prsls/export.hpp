#pragma once
/// @file
/// What of libprsls a program or a plugin sees. The library is compiled with its symbols hidden
/// (-fvisibility=hidden); each public header declares its contents between PRSLS_PUBLIC_BEGIN
/// and PRSLS_PUBLIC_END, which give them default visibility, so that the library exports its
/// API and keeps the rest (the headers under detail/, what the .cpp files keep to themselves)
/// to itself.

#define PRSLS_PUBLIC_BEGIN _Pragma("GCC visibility push(default)")
#define PRSLS_PUBLIC_END _Pragma("GCC visibility pop")
/// A member of a public class that only the library's own code calls (the tests link the static
/// library): kept out of the shared library's exports.
#define PRSLS_INTERNAL __attribute__((visibility("hidden")))
