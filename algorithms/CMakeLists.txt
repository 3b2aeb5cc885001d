# algorithms library
