// GoogleTest's main for the tests that drive Qt objects (links, sessions,
// processes, timers): one QCoreApplication for the whole run, made before
// the first test and gone after the last.

#include <QCoreApplication>

#include <gtest/gtest.h>

#include <optional>

int main(int argc, char **argv)
{
    ::testing::InitGoogleTest(&argc, argv);
    // A test file that makes its own application object at namespace scope
    // keeps it; Qt allows one.
    std::optional<QCoreApplication> app;
    if (!QCoreApplication::instance())
        app.emplace(argc, argv);
    return RUN_ALL_TESTS();
}
