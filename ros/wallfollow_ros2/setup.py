from setuptools import setup

setup(
    name="wallfollow_ros2",
    version="0.2.0",
    packages=["wallfollow_ros2"],
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/wallfollow_ros2"]),
        ("share/wallfollow_ros2", ["package.xml"]),
        ("share/wallfollow_ros2/launch", ["launch/wallfollow.launch.py"]),
    ],
    install_requires=["setuptools"],
    entry_points={"console_scripts": ["wallfollow_node = wallfollow_ros2.node:main"]},
)
