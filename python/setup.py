from setuptools import setup

# The pure-Python encoder and robot logic (numpy only): pip install ./python
setup(name="wallfollow", version="0.2.0", packages=["wallfollow"], install_requires=["numpy"])
