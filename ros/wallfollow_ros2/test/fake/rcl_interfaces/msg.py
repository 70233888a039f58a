class ParameterDescriptor:
    def __init__(self, dynamic_typing=False, **kwargs):
        self.dynamic_typing = dynamic_typing
