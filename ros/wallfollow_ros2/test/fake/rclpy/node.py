import rclpy

from rcl_interfaces.msg import ParameterDescriptor


class InvalidParameterTypeException(Exception):
    pass


class _Param:
    def __init__(self, value):
        self.value = value


class _Time:
    def __init__(self, ns):
        self.nanoseconds = ns


class _Clock:
    def __init__(self):
        self.t = 0.0

    def now(self):
        return _Time(int(round(self.t * 1e9)))


class _Logger:
    def __init__(self):
        self.warnings = []

    def warn(self, text, **kwargs):
        self.warnings.append(text)

    info = error = warn


class _Publisher:
    def __init__(self, topic):
        self.topic = topic

    def publish(self, msg):
        if not rclpy.ok():
            raise RuntimeError("publish after rclpy shutdown")  # rclpy's RCLError in real life
        rclpy.EVENTS.append(("publish", self.topic, msg))


class Node:
    def __init__(self, name):
        self.name = name
        self._params = {}
        self.clock = _Clock()
        self.logger = _Logger()
        self.subscriptions = []
        self.timers = []
        self.destroyed = False

    def declare_parameter(self, name, value=None, descriptor=None):
        descriptor = descriptor or ParameterDescriptor()
        given = rclpy.OVERRIDES.get(name, value)
        if not descriptor.dynamic_typing and value is not None and type(given) is not type(value):
            raise InvalidParameterTypeException(
                f"Trying to set parameter '{name}' to '{given}' of type '{type(given).__name__}', "
                f"expecting type '{type(value).__name__}'")
        self._params[name] = given
        return _Param(given)

    def get_parameter(self, name):
        return _Param(self._params[name])

    def create_publisher(self, msg_type, topic, qos):
        return _Publisher(topic)

    def create_subscription(self, msg_type, topic, callback, qos):
        self.subscriptions.append((msg_type, topic, callback, qos))
        return object()

    def create_timer(self, period, callback):
        self.timers.append((period, callback))
        return object()

    def get_clock(self):
        return self.clock

    def get_logger(self):
        return self.logger

    def destroy_node(self):
        self.destroyed = True
